// nnet/nnet-nnet.h -- a network: a chain of components.
//
// The leading components that need whole utterances (GlobalNormalize,
// Splice) form the network's input transform; from FrameLocalBegin() on,
// every component treats rows independently, so training runs that part on
// shuffled minibatches.
//
// Model file: "<Nnet> <Version> 1" then the components, then "</Nnet>",
// in Kaldi's binary or text encoding.  Files are written atomically.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_NNET_H_
#define LIPKIT_NNET_NNET_NNET_H_

#include <istream>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "nnet/nnet-component.h"

namespace lipkit {

template <typename Real>
class Nnet {
 public:
  typedef Matrix<Real> Mat;
  typedef Vector<Real> Vec;
  static constexpr int32 kVersion = 1;

  Nnet() = default;
  Nnet(const Nnet &other);
  Nnet &operator=(const Nnet &other);
  Nnet(Nnet &&) = default;
  Nnet &operator=(Nnet &&) = default;

  int32 NumComponents() const { return components_.size(); }
  const Component<Real> &GetComponent(int32 c) const;
  Component<Real> &GetComponent(int32 c);
  /// Appends, checking that its input dim matches the current output dim.
  void AppendComponent(std::unique_ptr<Component<Real>> c);
  /// Inserts before position `pos` (0..NumComponents()) and checks dims.
  void InsertComponent(int32 pos, std::unique_ptr<Component<Real>> c);
  void RemoveComponent(int32 c);
  /// Appends every component of `other`.
  void AppendNnet(const Nnet &other);

  int32 InputDim() const;
  int32 OutputDim() const;
  /// The output dim of component c - 1 (InputDim() for c == 0).
  int32 DimAt(int32 c) const;
  /// First index from which every component is frame-local.
  int32 FrameLocalBegin() const;

  /// Runs components [begin, end) on `in` (end = -1: all).  Stateless
  /// between calls; safe on whole utterances (Splice).
  void Feedforward(const Mat &in, Mat *out, int32 begin = 0,
                   int32 end = -1) const;

  /// Training forward over [begin, NumComponents()), keeping every
  /// activation for Backprop.  Returns the network output.
  const Mat &Propagate(const Mat &in, int32 begin);
  /// Back-propagates d objective / d (output of component end - 1) down to
  /// `begin` of the last Propagate, updating every updatable component that
  /// is not frozen.  Stops as soon as no trainable component lies below.
  void Backprop(const Mat &out_diff, int32 end, const SgdOptions &opts);
  /// Activation at the input of component c from the last Propagate.
  const Mat &Activation(int32 c) const { return activations_[c]; }

  /// Updatable components' parameters, concatenated.
  int32 NumParams() const;
  void GetParams(Vec *params) const;
  void SetParams(const Vec &params);
  /// Forgets the momentum of every updatable component.
  void ResetMomentum();
  /// Freezes (or unfreezes) component c; an error if it has no parameters.
  void SetFrozen(int32 c, bool frozen);

  /// Throws if the dims do not chain or a trainable component sits before
  /// a whole-utterance component (it could never be trained).
  void Check() const;
  /// A multi-line description: one line per component and totals.
  std::string Info() const;

  void Read(std::istream &is, bool binary);
  void Write(std::ostream &os, bool binary) const;
  /// Reads a model file; errors name the file.
  void Read(const std::string &rxfilename);
  /// Writes a model: to a temporary name then renamed for plain files, so a
  /// crash never leaves half a model.
  void Write(const std::string &wxfilename, bool binary) const;

 private:
  std::vector<std::unique_ptr<Component<Real>>> components_;
  // Training buffers, reused across minibatches (no per-batch allocation
  // once sizes settle).
  std::vector<Mat> activations_, diffs_;
  int32 prop_begin_ = 0;
  mutable Mat scratch_[2];
};

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_NNET_H_
