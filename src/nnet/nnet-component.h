// nnet/nnet-component.h -- the layers of a network.
//
// A component maps a minibatch (one row per frame) of InputDim() columns to
// OutputDim() columns.  Components are templated on the float type: models
// are float (BaseFloat); double instances exist so that unit tests can
// check gradients against finite differences in double precision.
//
// Model encoding (Kaldi nnet1 style, binary or text):
//   <AffineTransform> <out-dim> <in-dim> <LearnRateCoef> 1 <BiasLearnRateCoef> 1
//    [ weights ] [ bias ] <!EndOfComponent>
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_COMPONENT_H_
#define LIPKIT_NNET_NNET_COMPONENT_H_

#include <istream>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "base/types.h"
#include "matrix/matrix-common.h"
#include "nnet/nnet-math.h"

namespace lipkit {

/// Settings of one stochastic-gradient step.  The gradient is that of the
/// objective summed over the minibatch's frames (as Kaldi's nnet1), so the
/// step scales with the minibatch size.
struct SgdOptions {
  double learn_rate = 0.008;
  double momentum = 0.0;
  /// L2 penalty per frame: each step also subtracts
  /// learn_rate * l2_penalty * num_frames * W (weights only).
  double l2_penalty = 0.0;
};

/// The fields of one prototype line "<Type> <Key> value <Key> value ...".
/// Getters mark a field used; Finish() rejects fields no one used.
class ProtoLine {
 public:
  /// Parses the line; throws naming `where` (e.g. "proto.txt line 3").
  ProtoLine(const std::string &line, const std::string &where);
  const std::string &type() const { return type_; }
  const std::string &where() const { return where_; }
  bool Has(const std::string &key) const;
  int32 GetInt(const std::string &key, int32 default_value);
  /// Throws if the field is missing.
  int32 GetInt(const std::string &key);
  double GetDouble(const std::string &key, double default_value);
  std::string GetString(const std::string &key,
                        const std::string &default_value);
  void Finish() const;

 private:
  std::string type_, where_;
  std::map<std::string, std::string> fields_;
  mutable std::map<std::string, bool> used_;
};

template <typename Real>
class Component {
 public:
  typedef Matrix<Real> Mat;
  typedef Vector<Real> Vec;

  Component(int32 input_dim, int32 output_dim)
      : input_dim_(input_dim), output_dim_(output_dim) {}
  virtual ~Component() = default;

  /// The token naming the type, e.g. "<AffineTransform>".
  virtual const char *Type() const = 0;
  virtual std::unique_ptr<Component> Copy() const = 0;
  int32 InputDim() const { return input_dim_; }
  int32 OutputDim() const { return output_dim_; }
  /// False for components that mix rows (Splice needs whole utterances).
  virtual bool IsFrameLocal() const { return true; }
  virtual bool IsUpdatable() const { return false; }

  /// out (resized) = f(in); in is num_frames x InputDim().
  virtual void Propagate(const Mat &in, Mat *out) const = 0;
  /// in_diff (resized) = d objective / d in, given the forward pass's in
  /// and out and out_diff = d objective / d out.
  virtual void Backprop(const Mat &in, const Mat &out, const Mat &out_diff,
                        Mat *in_diff) const = 0;

  /// One line describing the component (dims, parameter statistics).
  virtual std::string Info() const;

  /// Writes type, dims, data and <!EndOfComponent>.
  void Write(std::ostream &os, bool binary) const;
  /// Reads one component; nullptr when the next token is </Nnet>.
  static std::unique_ptr<Component> Read(std::istream &is, bool binary);
  /// A component of the type `token` with its dims; nullptr if the type is
  /// unknown.
  static std::unique_ptr<Component> NewOfType(const std::string &token,
                                              int32 input_dim,
                                              int32 output_dim);
  /// Builds a component from a prototype line.  `input_dim` is the output
  /// dim of the previous component (used when the line has no <InputDim>).
  static std::unique_ptr<Component> NewFromProto(ProtoLine *line,
                                                 int32 input_dim,
                                                 GaussRandom *rng);

 protected:
  /// Component-specific initialisation from a prototype line.
  virtual void InitFromProto(ProtoLine *, GaussRandom *) {}
  virtual void ReadData(std::istream &, bool) {}
  virtual void WriteData(std::ostream &, bool) const {}
  int32 input_dim_, output_dim_;
};

/// A component with a weight matrix and (optionally) a bias vector, trained
/// by SGD with momentum.  Frozen (both learning-rate coefficients 0) means
/// never updated.
template <typename Real>
class UpdatableComponent : public Component<Real> {
 public:
  typedef Matrix<Real> Mat;
  typedef Vector<Real> Vec;
  UpdatableComponent(int32 input_dim, int32 output_dim, bool has_bias)
      : Component<Real>(input_dim, output_dim), has_bias_(has_bias) {}

  bool IsUpdatable() const override { return true; }
  bool IsFrozen() const {
    return learn_rate_coef_ == 0 && (!has_bias_ || bias_learn_rate_coef_ == 0);
  }
  bool HasBias() const { return has_bias_; }
  /// Frozen: both coefficients 0; unfrozen: both 1.
  void SetFrozen(bool frozen);
  Real learn_rate_coef() const { return learn_rate_coef_; }
  void SetLearnRateCoef(Real weight_coef, Real bias_coef) {
    learn_rate_coef_ = weight_coef;
    bias_learn_rate_coef_ = bias_coef;
  }

  /// Number of parameters (weights then bias, row-major).
  int32 NumParams() const { return weights_.size() + bias_.size(); }
  void GetParams(Vec *params) const;
  void SetParams(const Vec &params);
  const Mat &weights() const { return weights_; }
  const Vec &bias() const { return bias_; }
  Mat *mutable_weights() { return &weights_; }
  Vec *mutable_bias() { return &bias_; }

  /// Gradient of the objective summed over rows with respect to the
  /// parameters, flattened as GetParams() (for tests and diagnostics).
  void ComputeGradient(const Mat &in, const Mat &out_diff, Vec *grad);
  /// Forgets the momentum history (each epoch starts afresh, as each
  /// epoch is a separate process in Kaldi's nnet1, so that a resumed run
  /// trains exactly as an uninterrupted one).
  void ResetMomentum() {
    weights_corr_.resize(0, 0);
    bias_corr_.resize(0);
    corr_scaled_ = false;
  }
  /// One step: corr = momentum * corr + gradient; W -= lr * coef * corr.
  /// (The momentum factor is applied to corr at the end of each step, in
  /// the same pass as the weight update, so the next step's GEMM adds to
  /// corr with beta = 1 instead of making a pass of its own to scale it; a
  /// change of momentum between steps takes effect one step later.)
  void Update(const Mat &in, const Mat &out_diff, const SgdOptions &opts);

  std::string Info() const override;

 protected:
  /// weights_corr_ = beta * weights_corr_ + dW (bias likewise); the
  /// buffers are sized and zeroed by the caller.
  virtual void AccumulateGradient(const Mat &in, const Mat &out_diff,
                                  Real beta) = 0;
  /// Weights N(0, <ParamStddev>^2) (default 1/sqrt(cols), LeCun's
  /// initialisation, which SELU networks need), bias
  /// <BiasMean> + U(-<BiasRange>/2, <BiasRange>/2).
  void InitParams(int32 rows, int32 cols, ProtoLine *line, GaussRandom *rng);
  /// Reads what WriteData writes and checks the weights are rows x cols.
  void ReadParams(std::istream &is, bool binary, int32 rows, int32 cols);
  void WriteData(std::ostream &os, bool binary) const override;
  void EnsureCorrSized();

  bool has_bias_;
  Mat weights_;
  Vec bias_;  // empty when !has_bias_
  Real learn_rate_coef_ = 1, bias_learn_rate_coef_ = 1;
  Mat weights_corr_;
  Vec bias_corr_;
  bool corr_scaled_ = false;  // corr already holds momentum * corr
};

/// y = x W^T + b;  W is OutputDim() x InputDim().
template <typename Real>
class AffineComponent : public UpdatableComponent<Real> {
 public:
  typedef Matrix<Real> Mat;
  AffineComponent(int32 input_dim, int32 output_dim, bool has_bias = true)
      : UpdatableComponent<Real>(input_dim, output_dim, has_bias) {}
  const char *Type() const override {
    return this->has_bias_ ? "<AffineTransform>" : "<LinearTransform>";
  }
  std::unique_ptr<Component<Real>> Copy() const override {
    return std::unique_ptr<Component<Real>>(new AffineComponent(*this));
  }
  void Propagate(const Mat &in, Mat *out) const override;
  void Backprop(const Mat &in, const Mat &out, const Mat &out_diff,
                Mat *in_diff) const override;

 protected:
  void AccumulateGradient(const Mat &in, const Mat &out_diff,
                          Real beta) override;
  void InitFromProto(ProtoLine *line, GaussRandom *rng) override;
  void ReadData(std::istream &is, bool binary) override;
};

/// Convolution over time and frequency of a spliced input laid out
/// frame-major (num_frames blocks of num_bins, as Splice writes it).
/// Each of num_filters filters spans all num_frames frames and patch_bins
/// consecutive bins; it slides along frequency by patch_step bins, giving
/// num_positions = (num_bins - patch_bins) / patch_step + 1 positions.
/// Output layout: position-major, filter-minor (column p * num_filters + f),
/// which is exactly the (N * num_positions) x num_filters result of one
/// GEMM over the im2col patch matrix.  No pooling (the paper has none).
template <typename Real>
class TimeFreqConvolution : public UpdatableComponent<Real> {
 public:
  typedef Matrix<Real> Mat;
  TimeFreqConvolution(int32 input_dim, int32 output_dim)
      : UpdatableComponent<Real>(input_dim, output_dim, true) {}
  const char *Type() const override { return "<TimeFreqConvolution>"; }
  std::unique_ptr<Component<Real>> Copy() const override {
    return std::unique_ptr<Component<Real>>(new TimeFreqConvolution(*this));
  }
  void Propagate(const Mat &in, Mat *out) const override;
  void Backprop(const Mat &in, const Mat &out, const Mat &out_diff,
                Mat *in_diff) const override;
  std::string Info() const override;
  int32 NumPositions() const { return num_positions_; }
  int32 NumFrames() const { return num_frames_; }
  int32 NumBins() const { return num_bins_; }
  int32 PatchBins() const { return patch_bins_; }
  int32 PatchStep() const { return patch_step_; }
  int32 NumFilters() const { return num_filters_; }

 protected:
  void AccumulateGradient(const Mat &in, const Mat &out_diff,
                          Real beta) override;
  void InitFromProto(ProtoLine *line, GaussRandom *rng) override;
  void ReadData(std::istream &is, bool binary) override;
  void WriteData(std::ostream &os, bool binary) const override;

 private:
  void SetGeometry(int32 num_frames, int32 num_bins, int32 patch_bins,
                   int32 patch_step, int32 num_filters, const char *where);
  /// patches_ = im2col(in): (N * num_positions) x (num_frames * patch_bins).
  void Im2Col(const Mat &in) const;
  int32 PatchDim() const { return num_frames_ * patch_bins_; }

  int32 num_frames_ = 0, num_bins_ = 0, patch_bins_ = 0, patch_step_ = 1;
  int32 num_filters_ = 0, num_positions_ = 0;
  mutable Mat patches_;  // scratch reused across minibatches
};

/// Context window: output row t is the concatenation of input rows t + o for
/// each offset o (clamped to the utterance), so it needs whole utterances.
template <typename Real>
class SpliceComponent : public Component<Real> {
 public:
  typedef Matrix<Real> Mat;
  SpliceComponent(int32 input_dim, int32 output_dim)
      : Component<Real>(input_dim, output_dim) {}
  const char *Type() const override { return "<Splice>"; }
  std::unique_ptr<Component<Real>> Copy() const override {
    return std::unique_ptr<Component<Real>>(new SpliceComponent(*this));
  }
  bool IsFrameLocal() const override { return false; }
  void Propagate(const Mat &in, Mat *out) const override;
  void Backprop(const Mat &in, const Mat &out, const Mat &out_diff,
                Mat *in_diff) const override;
  std::string Info() const override;
  const std::vector<int32> &offsets() const { return offsets_; }
  void SetOffsets(const std::vector<int32> &offsets);

 protected:
  void InitFromProto(ProtoLine *line, GaussRandom *rng) override;
  void ReadData(std::istream &is, bool binary) override;
  void WriteData(std::ostream &os, bool binary) const override;

 private:
  std::vector<int32> offsets_;
};

/// Global feature normalisation stored in the model: y = (x - mean) * inv_stddev.
/// Never trained.
template <typename Real>
class GlobalNormalize : public Component<Real> {
 public:
  typedef Matrix<Real> Mat;
  typedef Vector<Real> Vec;
  GlobalNormalize(int32 input_dim, int32 output_dim);
  const char *Type() const override { return "<GlobalNormalize>"; }
  std::unique_ptr<Component<Real>> Copy() const override {
    return std::unique_ptr<Component<Real>>(new GlobalNormalize(*this));
  }
  void Propagate(const Mat &in, Mat *out) const override;
  void Backprop(const Mat &in, const Mat &out, const Mat &out_diff,
                Mat *in_diff) const override;
  std::string Info() const override;
  /// Sets mean and inverse standard deviation from first- and second-order
  /// sums over `count` frames; a variance below `var_floor` is floored.
  void SetFromStats(const VectorD &sum, const VectorD &sum_sq, double count,
                    double var_floor = 1e-10);
  const Vec &mean() const { return mean_; }
  const Vec &inv_stddev() const { return inv_stddev_; }
  /// Mean 0, inverse standard deviation 1 (the prototype's identity).
  void InitFromProto(ProtoLine *line, GaussRandom *rng) override;

 protected:
  void ReadData(std::istream &is, bool binary) override;
  void WriteData(std::ostream &os, bool binary) const override;

 private:
  Vec mean_, inv_stddev_;
};

/// Element-wise nonlinearities and the output layers.  Each is written as
/// "<Type> dim dim <!EndOfComponent>".
#define LK_SIMPLE_COMPONENT_(Class, Token)                                   \
  template <typename Real>                                                   \
  class Class : public Component<Real> {                                     \
   public:                                                                   \
    typedef Matrix<Real> Mat;                                                \
    Class(int32 input_dim, int32 output_dim)                                 \
        : Component<Real>(input_dim, output_dim) {}                          \
    const char *Type() const override { return Token; }                      \
    std::unique_ptr<Component<Real>> Copy() const override {                 \
      return std::unique_ptr<Component<Real>>(new Class(*this));             \
    }                                                                        \
    void Propagate(const Mat &in, Mat *out) const override;                  \
    void Backprop(const Mat &in, const Mat &out, const Mat &out_diff,        \
                  Mat *in_diff) const override;                              \
  };

/// SELU (Klambauer et al. 2017): lambda * x for x > 0, else
/// lambda * alpha * (exp(x) - 1).
LK_SIMPLE_COMPONENT_(SeluComponent, "<Selu>")
LK_SIMPLE_COMPONENT_(SigmoidComponent, "<Sigmoid>")
LK_SIMPLE_COMPONENT_(TanhComponent, "<Tanh>")
LK_SIMPLE_COMPONENT_(RectifiedLinearComponent, "<RectifiedLinear>")
/// Row-wise softmax (posteriors).
LK_SIMPLE_COMPONENT_(SoftmaxComponent, "<Softmax>")
/// Row-wise log-softmax (log-posteriors).
LK_SIMPLE_COMPONENT_(LogSoftmaxComponent, "<LogSoftmax>")
#undef LK_SIMPLE_COMPONENT_

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_COMPONENT_H_
