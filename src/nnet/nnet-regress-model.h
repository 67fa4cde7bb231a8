// nnet/nnet-regress-model.h -- the regressor's network: the acoustic model
// cut at its bottleneck and frozen (or re-initialised for the baseline, or
// with its top layers unfrozen), an optional context splice of the
// bottleneck, and the regression head appended to it.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_REGRESS_MODEL_H_
#define LIPKIT_NNET_NNET_REGRESS_MODEL_H_

#include <string>
#include <vector>

#include "nnet/nnet-nnet.h"
#include "util/options-itf.h"

namespace lipkit {

// ------------------------------------------------------- building the model

/// How the regressor is made from the acoustic model.
struct RegressorOptions {
  /// Index of the last component kept (the bottleneck); -1: automatic (see
  /// FindBottleneck()).
  int32 cut_at = -1;
  /// Number of components with parameters directly below the head that are
  /// trained too (0: only the head, as the paper).
  int32 unfreeze_top = 0;
  /// Re-initialise every layer and train all of them (the paper's baseline).
  bool random_init = false;
  /// Seed of --random-init and of a random head (--head-param-stddev).
  uint32 seed = 777;
  /// Standard deviation of the head's initial weights; 0 starts from zero
  /// weights, so the initial model predicts the median of the training
  /// targets (its bias), the best constant under MAE.
  double head_param_stddev = 0.0;
  /// Frames of the bottleneck the head sees, as comma-separated offsets
  /// ("-8,-4,0,4,8"); "0" (the paper's) sees the current frame only.  More
  /// than one offset appends a frozen <Splice> after the bottleneck: a
  /// linear head on it is a temporal filter over the bottleneck features.
  std::string context = "0";
  /// Units of a hidden SELU layer between the bottleneck (or its context)
  /// and the output layer; 0 (the paper's) makes the head linear.
  int32 head_hidden_dim = 0;
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// The automatic bottleneck rule.  The network must end in <Softmax> or
/// <LogSoftmax> (an acoustic model).  The classification layer is the last
/// <AffineTransform>/<LinearTransform> before the trailing parameter-free
/// components; the bottleneck is, among the <AffineTransform> and
/// <LinearTransform> components before the classification layer, the last
/// one of the smallest output dim (the paper's 512-unit linear layer).
/// Returns its index; throws, saying why, if there is none.
int32 FindBottleneck(const Nnet<BaseFloat> &am);

/// Parses RegressorOptions::context ("-4,0,4"): distinct integers in
/// increasing order, each within +-100 frames.  Throws, quoting the string.
std::vector<int32> ParseContextOffsets(const std::string &context);

/// Builds the regressor body: components [0, cut_at] of `am` (cut_at < 0:
/// FindBottleneck()), every one frozen; or with opts.random_init, every
/// component with parameters re-initialised (RandomizeParams()) and left
/// trainable; otherwise opts.unfreeze_top components with parameters from
/// the top down are unfrozen.  With more than one opts.context offset a
/// <Splice> of those offsets follows the bottleneck (the layers below it
/// then stay frozen: whole-utterance components are computed once).  Logs
/// what was cut.  Throws if cut_at is out of range or unfreeze_top exceeds
/// the trainable components available.
void MakeRegressorBody(const Nnet<BaseFloat> &am, const RegressorOptions &opts,
                       Nnet<BaseFloat> *body);

/// Re-initialises every component with parameters as a prototype line with
/// no options would (weights N(0, 1/fan-in), LeCun's initialisation, which
/// SELU networks need; bias 0), in component order from `seed`.
void RandomizeParams(uint32 seed, Nnet<BaseFloat> *nnet);

/// Appends the regression head: an <AffineTransform> from the body's output
/// dim to bias.size() outputs, weights N(0, stddev^2) (zero if stddev == 0)
/// from `seed`, bias `bias`, trainable.
void AppendRegressionHead(const VectorF &bias, double stddev, uint32 seed,
                          Nnet<BaseFloat> *nnet);

/// Appends a hidden layer to the head: an <AffineTransform> from the
/// network's output dim to `dim`, weights N(0, 1/fan-in) (LeCun's, for
/// SELU) from `seed`, bias 0, trainable, then a <Selu>.
void AppendHeadHiddenLayer(int32 dim, uint32 seed, Nnet<BaseFloat> *nnet);

/// Index of the lowest trainable (updatable and not frozen) component;
/// NumComponents() if there is none.
int32 FirstTrainable(const Nnet<BaseFloat> &nnet);

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_REGRESS_MODEL_H_
