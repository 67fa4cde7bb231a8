// nnet/nnet-component.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics
// when Eigen's packet code is inlined here (a known false positive of the
// compiler); it says nothing about this file's code.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

#include "nnet/nnet-component.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "base/log.h"
#include "base/read-limits.h"
#include "matrix/kaldi-matrix.h"
#include "nnet/nnet-parallel.h"
#include "util/io-funcs.h"
#include "util/text-utils.h"

namespace lipkit {

// ---------------------------------------------------------------- ProtoLine

ProtoLine::ProtoLine(const std::string &line, const std::string &where)
    : where_(where) {
  std::istringstream is(line);
  std::vector<std::string> tok;
  std::string t;
  while (is >> t) tok.push_back(t);
  if (tok.empty() || tok[0].size() < 3 || tok[0].front() != '<' ||
      tok[0].back() != '>')
    LK_ERR << where << ": expected a component type such as <AffineTransform>"
           << ", got '" << line << "'";
  type_ = tok[0];
  if ((tok.size() - 1) % 2 != 0)
    LK_ERR << where << ": expected <Key> value pairs after " << type_;
  for (size_t i = 1; i + 1 < tok.size(); i += 2) {
    if (tok[i].front() != '<' || tok[i].back() != '>')
      LK_ERR << where << ": expected a <Key>, got '" << tok[i] << "'";
    if (fields_.count(tok[i]))
      LK_ERR << where << ": field " << tok[i] << " given twice";
    fields_[tok[i]] = tok[i + 1];
    used_[tok[i]] = false;
  }
}

bool ProtoLine::Has(const std::string &key) const {
  return fields_.count(key) != 0;
}

int32 ProtoLine::GetInt(const std::string &key, int32 default_value) {
  auto it = fields_.find(key);
  if (it == fields_.end()) return default_value;
  used_[key] = true;
  char *end = nullptr;
  long v = std::strtol(it->second.c_str(), &end, 10);
  if (*end != '\0' || it->second.empty())
    LK_ERR << where_ << ": " << key << " expects an integer, got '"
           << it->second << "'";
  return static_cast<int32>(v);
}

int32 ProtoLine::GetInt(const std::string &key) {
  if (!Has(key)) LK_ERR << where_ << ": " << type_ << " needs " << key;
  return GetInt(key, 0);
}

double ProtoLine::GetDouble(const std::string &key, double default_value) {
  auto it = fields_.find(key);
  if (it == fields_.end()) return default_value;
  used_[key] = true;
  char *end = nullptr;
  double v = std::strtod(it->second.c_str(), &end);
  if (*end != '\0' || it->second.empty() || !std::isfinite(v))
    LK_ERR << where_ << ": " << key << " expects a number, got '"
           << it->second << "'";
  return v;
}

std::string ProtoLine::GetString(const std::string &key,
                                 const std::string &default_value) {
  auto it = fields_.find(key);
  if (it == fields_.end()) return default_value;
  used_[key] = true;
  return it->second;
}

void ProtoLine::Finish() const {
  for (const auto &kv : used_)
    if (!kv.second)
      LK_ERR << where_ << ": unknown field " << kv.first << " for " << type_;
}

// ---------------------------------------------------------------- Component

template <typename Real>
std::string Component<Real>::Info() const {
  std::ostringstream os;
  os << Type() << " input-dim " << input_dim_ << ", output-dim "
     << output_dim_;
  return os.str();
}

template <typename Real>
void Component<Real>::Write(std::ostream &os, bool binary) const {
  WriteToken(os, binary, Type());
  WriteBasicType(os, binary, output_dim_);
  WriteBasicType(os, binary, input_dim_);
  if (!binary) os << '\n';
  WriteData(os, binary);
  WriteToken(os, binary, "<!EndOfComponent>");
  if (!binary) os << '\n';
}

template <typename Real>
std::unique_ptr<Component<Real>> Component<Real>::Read(std::istream &is,
                                                       bool binary) {
  std::string token;
  ReadToken(is, binary, &token);
  if (token == "</Nnet>") return nullptr;
  int32 output_dim, input_dim;
  ReadBasicType(is, binary, &output_dim);
  ReadBasicType(is, binary, &input_dim);
  if (input_dim <= 0 || output_dim <= 0)
    LK_ERR << "Component " << token << " has bad dimensions " << input_dim
           << " -> " << output_dim;
  // The shared limit of base/read-limits.h: a frame of either side, and
  // the weights of a full transform, before anything is allocated.
  CheckReadSize(token + " input dim", input_dim);
  CheckReadSize(token + " output dim", output_dim);
  if (token == "<AffineTransform>" || token == "<LinearTransform>")
    CheckReadSize(token + " weights", output_dim, input_dim);
  std::unique_ptr<Component> c = NewOfType(token, input_dim, output_dim);
  if (!c) LK_ERR << "Unknown component type " << token;
  c->ReadData(is, binary);
  ExpectToken(is, binary, "<!EndOfComponent>");
  return c;
}

template <typename Real>
std::unique_ptr<Component<Real>> Component<Real>::NewOfType(
    const std::string &token, int32 in, int32 out) {
  Component *c = nullptr;
  if (token == "<AffineTransform>") c = new AffineComponent<Real>(in, out);
  else if (token == "<LinearTransform>")
    c = new AffineComponent<Real>(in, out, false);
  else if (token == "<TimeFreqConvolution>")
    c = new TimeFreqConvolution<Real>(in, out);
  else if (token == "<Splice>") c = new SpliceComponent<Real>(in, out);
  else if (token == "<GlobalNormalize>")
    c = new GlobalNormalize<Real>(in, out);
  else if (token == "<Selu>") c = new SeluComponent<Real>(in, out);
  else if (token == "<Sigmoid>") c = new SigmoidComponent<Real>(in, out);
  else if (token == "<Tanh>") c = new TanhComponent<Real>(in, out);
  else if (token == "<RectifiedLinear>")
    c = new RectifiedLinearComponent<Real>(in, out);
  else if (token == "<Softmax>") c = new SoftmaxComponent<Real>(in, out);
  else if (token == "<LogSoftmax>")
    c = new LogSoftmaxComponent<Real>(in, out);
  return std::unique_ptr<Component>(c);
}

template <typename Real>
std::unique_ptr<Component<Real>> Component<Real>::NewFromProto(
    ProtoLine *line, int32 input_dim, GaussRandom *rng) {
  int32 in = line->GetInt("<InputDim>", input_dim);
  if (in <= 0)
    LK_ERR << line->where() << ": the first component needs <InputDim>";
  int32 out = line->GetInt("<OutputDim>", -1);
  std::unique_ptr<Component> c = NewOfType(line->type(), in, out);
  if (!c) LK_ERR << line->where() << ": unknown component type " << line->type();
  c->InitFromProto(line, rng);
  if (c->output_dim_ == -1) c->output_dim_ = in;
  // Components without their own dimension rule keep in == out.
  if (!c->IsUpdatable() && c->IsFrameLocal() && c->output_dim_ != in)
    LK_ERR << line->where() << ": " << line->type()
           << " needs <OutputDim> equal to <InputDim> (" << in << "), got "
           << c->output_dim_;
  line->Finish();
  return c;
}

// ------------------------------------------------------ UpdatableComponent

template <typename Real>
void UpdatableComponent<Real>::SetFrozen(bool frozen) {
  learn_rate_coef_ = bias_learn_rate_coef_ = frozen ? 0 : 1;
}

template <typename Real>
void UpdatableComponent<Real>::GetParams(Vec *params) const {
  params->resize(NumParams());
  params->head(weights_.size()) =
      Eigen::Map<const Vec>(weights_.data(), weights_.size());
  if (has_bias_) params->tail(bias_.size()) = bias_;
}

template <typename Real>
void UpdatableComponent<Real>::SetParams(const Vec &params) {
  LK_ASSERT(params.size() == NumParams());
  Eigen::Map<Vec>(weights_.data(), weights_.size()) =
      params.head(weights_.size());
  if (has_bias_) bias_ = params.tail(bias_.size());
}

template <typename Real>
void UpdatableComponent<Real>::EnsureCorrSized() {
  if (weights_corr_.rows() != weights_.rows() ||
      weights_corr_.cols() != weights_.cols()) {
    // Zeroed by the team: the first touch of fresh pages (page faults, slow
    // under a hypervisor) is the cost here, 14M floats for the paper's AM.
    weights_corr_.resize(weights_.rows(), weights_.cols());
    Real *g = weights_corr_.data();
    ParallelElements(weights_corr_.size(), [&](int64 b, int64 e) {
      std::fill(g + b, g + e, Real(0));
    });
  }
  if (bias_corr_.size() != bias_.size()) bias_corr_.setZero(bias_.size());
}

template <typename Real>
void UpdatableComponent<Real>::ComputeGradient(const Mat &in,
                                               const Mat &out_diff,
                                               Vec *grad) {
  EnsureCorrSized();
  AccumulateGradient(in, out_diff, 0);
  grad->resize(NumParams());
  grad->head(weights_.size()) =
      Eigen::Map<const Vec>(weights_corr_.data(), weights_corr_.size());
  if (has_bias_) grad->tail(bias_.size()) = bias_corr_;
  // The momentum history is meaningless after this; start afresh.
  weights_corr_.setZero();
  bias_corr_.setZero();
  corr_scaled_ = false;
}

template <typename Real>
void UpdatableComponent<Real>::Update(const Mat &in, const Mat &out_diff,
                                      const SgdOptions &opts) {
  if (IsFrozen()) return;
  EnsureCorrSized();
  const Real momentum = static_cast<Real>(opts.momentum);
  // corr = momentum * corr + gradient in the GEMM: beta = 1 when the last
  // step already scaled corr, 0 without momentum (corr is not read).
  AccumulateGradient(in, out_diff,
                     momentum == 0 ? Real(0) : corr_scaled_ ? Real(1) : momentum);
  typedef Eigen::Array<Real, Eigen::Dynamic, 1> Flat;
  const Real lr = opts.learn_rate * learn_rate_coef_;
  const Real decay =
      opts.l2_penalty != 0 && lr != 0
          ? static_cast<Real>(1.0 - lr * opts.l2_penalty * in.rows())
          : Real(1);
  Real *w = weights_.data(), *g = weights_corr_.data();
  if (lr != 0 || momentum != 0) {
    ParallelElements(weights_.size(), [&](int64 b, int64 e) {
      Eigen::Map<Flat> wb(w + b, e - b), gb(g + b, e - b);
      if (lr != 0) {
        if (decay != 1) wb *= decay;
        wb -= lr * gb;
      }
      if (momentum != 0) gb *= momentum;  // for the next step
    });
  }
  const Real lr_bias = opts.learn_rate * bias_learn_rate_coef_;
  if (has_bias_) {
    if (lr_bias != 0) bias_.noalias() -= lr_bias * bias_corr_;
    if (momentum != 0) bias_corr_ *= momentum;
  }
  corr_scaled_ = momentum != 0;
}

template <typename Real>
std::string UpdatableComponent<Real>::Info() const {
  std::ostringstream os;
  os << Component<Real>::Info() << ", params " << NumParams();
  if (IsFrozen()) os << ", frozen";
  else os << ", learn-rate-coef " << learn_rate_coef_;
  if (weights_.size() > 0) {
    double mean = weights_.template cast<double>().mean();
    double var = weights_.template cast<double>().array().square().mean() -
                 mean * mean;
    os << ", weights mean " << mean << " stddev "
       << std::sqrt(std::max(var, 0.0)) << " min " << weights_.minCoeff()
       << " max " << weights_.maxCoeff();
  }
  if (has_bias_ && bias_.size() > 0)
    os << ", bias mean " << bias_.template cast<double>().mean();
  return os.str();
}

template <typename Real>
void UpdatableComponent<Real>::InitParams(int32 rows, int32 cols,
                                          ProtoLine *line, GaussRandom *rng) {
  double stddev = line->GetDouble("<ParamStddev>", 1.0 / std::sqrt(cols));
  double bias_mean = line->GetDouble("<BiasMean>", 0.0);
  double bias_range = line->GetDouble("<BiasRange>", 0.0);
  learn_rate_coef_ = line->GetDouble("<LearnRateCoef>", 1.0);
  bias_learn_rate_coef_ = line->GetDouble("<BiasLearnRateCoef>", 1.0);
  if (stddev < 0 || bias_range < 0)
    LK_ERR << line->where() << ": <ParamStddev> and <BiasRange> must be >= 0";
  weights_.resize(rows, cols);
  for (int32 i = 0; i < rows; i++)
    for (int32 j = 0; j < cols; j++)
      weights_(i, j) = static_cast<Real>(stddev * rng->Next());
  if (has_bias_) {
    bias_.resize(rows);
    for (int32 i = 0; i < rows; i++)
      bias_(i) = static_cast<Real>(bias_mean +
                                   (rng->Uniform() - 0.5) * bias_range);
  } else {
    bias_.resize(0);
  }
}

template <typename Real>
void UpdatableComponent<Real>::ReadParams(std::istream &is, bool binary,
                                          int32 rows, int32 cols) {
  float coef;
  ExpectToken(is, binary, "<LearnRateCoef>");
  ReadBasicType(is, binary, &coef);
  learn_rate_coef_ = coef;
  if (has_bias_) {
    ExpectToken(is, binary, "<BiasLearnRateCoef>");
    ReadBasicType(is, binary, &coef);
    bias_learn_rate_coef_ = coef;
  }
  ReadKaldiMatrix(is, binary, &weights_);
  if (weights_.rows() != rows || weights_.cols() != cols)
    LK_ERR << this->Type() << ": weights are " << weights_.rows() << " x "
           << weights_.cols() << ", expected " << rows << " x " << cols;
  if (has_bias_) {
    ReadKaldiVector(is, binary, &bias_);
    if (bias_.size() != rows)
      LK_ERR << this->Type() << ": bias has dim " << bias_.size()
             << ", expected " << rows;
  }
  if (!weights_.allFinite() || (has_bias_ && !bias_.allFinite()))
    LK_ERR << this->Type() << ": parameters contain NaN or infinity";
}

template <typename Real>
void UpdatableComponent<Real>::WriteData(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "<LearnRateCoef>");
  WriteBasicType(os, binary, static_cast<float>(learn_rate_coef_));
  if (has_bias_) {
    WriteToken(os, binary, "<BiasLearnRateCoef>");
    WriteBasicType(os, binary, static_cast<float>(bias_learn_rate_coef_));
  }
  if (!binary) os << '\n';
  WriteKaldiMatrix(os, binary, weights_);
  if (has_bias_) WriteKaldiVector(os, binary, bias_);
}

// --------------------------------------------------------- AffineComponent

namespace {
/// (*sums)(c) = beta * (*sums)(c) + sum over r of m[r * cols + c], the
/// bias gradient; columns split over the team, rows summed in order.
template <typename Real>
void AddColumnSums(const Real *m, int64 rows, int64 cols, Real beta,
                   Vector<Real> *sums) {
  LK_ASSERT(sums->size() == cols);
  Real *out = sums->data();
  const int64 min_cols =
      std::max<int64>(16, rows > 0 ? kTeamMinElements / rows : cols);
  ParallelFor(cols, 16, min_cols, [&](int64 c0, int64 c1) {
    typedef Eigen::Array<Real, Eigen::Dynamic, 1> Flat;
    Eigen::Map<Flat> acc(out + c0, c1 - c0);
    if (beta == 0) acc.setZero(); else acc *= beta;
    Flat part = Flat::Zero(c1 - c0);
    for (int64 r = 0; r < rows; r++)
      part += Eigen::Map<const Flat>(m + r * cols + c0, c1 - c0);
    acc += part;
  });
}

/// Sets each of the `rows` rows of the dense matrix at `out` (row length
/// v.size()) to v: the bias, as the C of the GEMM that follows.
template <typename Real>
void FillRows(const Vector<Real> &v, Real *out, int64 rows) {
  const int64 cols = v.size();
  ParallelRows(rows, cols, [&](int64 r0, int64 r1) {
    for (int64 r = r0; r < r1; r++)
      std::memcpy(out + r * cols, v.data(), sizeof(Real) * cols);
  });
}
}  // namespace

template <typename Real>
void AffineComponent<Real>::Propagate(const Mat &in, Mat *out) const {
  LK_ASSERT(in.cols() == this->input_dim_);
  if (!this->has_bias_) {
    AddMatMat<Real>(1, in, false, this->weights_, true, 0, out);
    return;
  }
  // The bias enters as the GEMM's C with beta = 1: one pass over the output
  // instead of zeroing it and adding the bias after.
  out->resize(in.rows(), this->output_dim_);
  FillRows(this->bias_, out->data(), in.rows());
  AddMatMat<Real>(1, in, false, this->weights_, true, 1, out);
}

template <typename Real>
void AffineComponent<Real>::Backprop(const Mat &, const Mat &,
                                     const Mat &out_diff, Mat *in_diff) const {
  AddMatMat<Real>(1, out_diff, false, this->weights_, false, 0, in_diff);
}

template <typename Real>
void AffineComponent<Real>::AccumulateGradient(const Mat &in,
                                               const Mat &out_diff,
                                               Real beta) {
  AddMatMat<Real>(1, out_diff, true, in, false, beta, &this->weights_corr_);
  if (this->has_bias_)
    AddColumnSums(out_diff.data(), out_diff.rows(), out_diff.cols(), beta,
                  &this->bias_corr_);
}

template <typename Real>
void AffineComponent<Real>::InitFromProto(ProtoLine *line, GaussRandom *rng) {
  if (this->output_dim_ <= 0)
    LK_ERR << line->where() << ": " << line->type() << " needs <OutputDim>";
  this->InitParams(this->output_dim_, this->input_dim_, line, rng);
}

template <typename Real>
void AffineComponent<Real>::ReadData(std::istream &is, bool binary) {
  this->ReadParams(is, binary, this->output_dim_, this->input_dim_);
}

// ----------------------------------------------------- TimeFreqConvolution

template <typename Real>
void TimeFreqConvolution<Real>::SetGeometry(int32 num_frames, int32 num_bins,
                                            int32 patch_bins,
                                            int32 patch_step,
                                            int32 num_filters,
                                            const char *where) {
  if (num_frames <= 0 || num_bins <= 0 || patch_bins <= 0 ||
      patch_bins > num_bins || patch_step <= 0 || num_filters <= 0)
    LK_ERR << where << ": bad convolution geometry: frames " << num_frames
           << ", bins " << num_bins << ", patch-bins " << patch_bins
           << ", patch-step " << patch_step << ", filters " << num_filters;
  // In int64, and each product checked against the shared read limit, so
  // that a geometry whose products overflow int32 is refused rather than
  // wrapped (input dim, patch dim, output dim and weights all fit int32).
  const int64 positions = (num_bins - patch_bins) / patch_step + 1;
  const int64 in = static_cast<int64>(num_frames) * num_bins;
  if (this->input_dim_ != in)
    LK_ERR << where << ": convolution input dim " << this->input_dim_
           << " is not frames x bins = " << num_frames << " x " << num_bins
           << " = " << in;
  const std::string what = std::string(where) + " convolution";
  CheckReadSize(what + " patch (frames x patch-bins)", num_frames, patch_bins);
  CheckReadSize(what + " output (positions x filters)", positions,
                num_filters);
  CheckReadSize(what + " weights (filters x frames x patch-bins)",
                num_filters, num_frames, patch_bins);
  const int64 out = positions * num_filters;
  if (out > std::numeric_limits<int32>::max())
    LK_ERR << what << ": output dim positions x filters = " << positions
           << " x " << num_filters << " does not fit int32";
  if (this->output_dim_ > 0 && this->output_dim_ != out)
    LK_ERR << where << ": convolution output dim " << this->output_dim_
           << " is not positions x filters = " << positions << " x "
           << num_filters;
  num_frames_ = num_frames;
  num_bins_ = num_bins;
  patch_bins_ = patch_bins;
  patch_step_ = patch_step;
  num_filters_ = num_filters;
  num_positions_ = static_cast<int32>(positions);
  this->output_dim_ = static_cast<int32>(out);
}

template <typename Real>
void TimeFreqConvolution<Real>::Im2Col(const Mat &in) const {
  const int32 n = in.rows(), p = num_positions_, k = PatchDim();
  patches_.resize(static_cast<Eigen::Index>(n) * p, k);
  const size_t bytes = sizeof(Real) * patch_bins_;
  ParallelRows(n, static_cast<int64>(p) * k, [&](int64 r0, int64 r1) {
    for (int64 r = r0; r < r1; r++) {
      const Real *src = in.data() + static_cast<size_t>(r) * in.cols();
      for (int32 q = 0; q < p; q++) {
        Real *dst = patches_.data() + (static_cast<size_t>(r) * p + q) * k;
        const Real *s = src + q * patch_step_;
        for (int32 t = 0; t < num_frames_; t++)
          std::memcpy(dst + t * patch_bins_, s + t * num_bins_, bytes);
      }
    }
  });
}

template <typename Real>
void TimeFreqConvolution<Real>::Propagate(const Mat &in, Mat *out) const {
  LK_ASSERT(in.cols() == this->input_dim_);
  Im2Col(in);
  const int32 rows = patches_.rows(), k = PatchDim();
  out->resize(in.rows(), this->output_dim_);
  if (rows == 0) return;
  // Bias as the GEMM's C, beta = 1 (see AffineComponent::Propagate).
  FillRows(this->bias_, out->data(), rows);
  Gemm<Real>(false, true, rows, num_filters_, k, 1, patches_.data(), k,
             this->weights_.data(), k, 1, out->data(), num_filters_);
}

template <typename Real>
void TimeFreqConvolution<Real>::Backprop(const Mat &in, const Mat &,
                                         const Mat &out_diff,
                                         Mat *in_diff) const {
  const int32 n = in.rows(), p = num_positions_, k = PatchDim();
  Mat dpatches(static_cast<Eigen::Index>(n) * p, k);
  if (n > 0)
    Gemm<Real>(false, false, n * p, k, num_filters_, 1, out_diff.data(),
               num_filters_, this->weights_.data(), k, 0, dpatches.data(), k);
  in_diff->setZero(n, this->input_dim_);
  for (int32 r = 0; r < n; r++) {
    Real *dst = in_diff->data() + static_cast<size_t>(r) * this->input_dim_;
    for (int32 q = 0; q < p; q++) {
      const Real *src = dpatches.data() + (static_cast<size_t>(r) * p + q) * k;
      Real *d = dst + q * patch_step_;
      for (int32 t = 0; t < num_frames_; t++)
        for (int32 b = 0; b < patch_bins_; b++)
          d[t * num_bins_ + b] += src[t * patch_bins_ + b];
    }
  }
}

template <typename Real>
void TimeFreqConvolution<Real>::AccumulateGradient(const Mat &in,
                                                   const Mat &out_diff,
                                                   Real beta) {
  Im2Col(in);
  const int32 rows = patches_.rows(), k = PatchDim();
  if (rows > 0)
    Gemm<Real>(true, false, num_filters_, k, rows, 1, out_diff.data(),
               num_filters_, patches_.data(), k, beta,
               this->weights_corr_.data(), k);
  else
    this->weights_corr_ *= beta;
  AddColumnSums(out_diff.data(), rows, num_filters_, beta, &this->bias_corr_);
}

template <typename Real>
void TimeFreqConvolution<Real>::InitFromProto(ProtoLine *line,
                                              GaussRandom *rng) {
  int32 frames = line->GetInt("<NumFrames>");
  int32 bins = line->GetInt("<NumBins>", this->input_dim_ / std::max(frames, 1));
  SetGeometry(frames, bins, line->GetInt("<PatchBins>"),
              line->GetInt("<PatchStep>", 1), line->GetInt("<NumFilters>"),
              line->where().c_str());
  this->InitParams(num_filters_, PatchDim(), line, rng);
}

template <typename Real>
void TimeFreqConvolution<Real>::ReadData(std::istream &is, bool binary) {
  int32 frames, bins, patch_bins, step, filters;
  ExpectToken(is, binary, "<NumFrames>");
  ReadBasicType(is, binary, &frames);
  ExpectToken(is, binary, "<NumBins>");
  ReadBasicType(is, binary, &bins);
  ExpectToken(is, binary, "<PatchBins>");
  ReadBasicType(is, binary, &patch_bins);
  ExpectToken(is, binary, "<PatchStep>");
  ReadBasicType(is, binary, &step);
  ExpectToken(is, binary, "<NumFilters>");
  ReadBasicType(is, binary, &filters);
  SetGeometry(frames, bins, patch_bins, step, filters, "<TimeFreqConvolution>");
  this->ReadParams(is, binary, num_filters_, PatchDim());
}

template <typename Real>
void TimeFreqConvolution<Real>::WriteData(std::ostream &os,
                                          bool binary) const {
  WriteToken(os, binary, "<NumFrames>");
  WriteBasicType(os, binary, num_frames_);
  WriteToken(os, binary, "<NumBins>");
  WriteBasicType(os, binary, num_bins_);
  WriteToken(os, binary, "<PatchBins>");
  WriteBasicType(os, binary, patch_bins_);
  WriteToken(os, binary, "<PatchStep>");
  WriteBasicType(os, binary, patch_step_);
  WriteToken(os, binary, "<NumFilters>");
  WriteBasicType(os, binary, num_filters_);
  UpdatableComponent<Real>::WriteData(os, binary);
}

template <typename Real>
std::string TimeFreqConvolution<Real>::Info() const {
  std::ostringstream os;
  os << UpdatableComponent<Real>::Info() << ", frames " << num_frames_
     << ", bins " << num_bins_ << ", patch " << num_frames_ << "x"
     << patch_bins_ << " step " << patch_step_ << ", filters " << num_filters_
     << ", positions " << num_positions_;
  return os.str();
}

// --------------------------------------------------------- SpliceComponent

template <typename Real>
void SpliceComponent<Real>::SetOffsets(const std::vector<int32> &offsets) {
  if (offsets.empty()) LK_ERR << "<Splice> needs at least one offset";
  const int64 out = static_cast<int64>(this->input_dim_) * offsets.size();
  if (out > std::numeric_limits<int32>::max())
    LK_ERR << "<Splice>: output dim input dim x offsets = " << this->input_dim_
           << " x " << offsets.size() << " does not fit int32";
  offsets_ = offsets;
  this->output_dim_ = static_cast<int32>(out);
}

template <typename Real>
void SpliceComponent<Real>::Propagate(const Mat &in, Mat *out) const {
  LK_ASSERT(in.cols() == this->input_dim_);
  const int32 t_max = in.rows(), d = this->input_dim_;
  out->resize(t_max, this->output_dim_);
  ParallelRows(t_max, this->output_dim_, [&](int64 t0, int64 t1) {
    for (int64 t = t0; t < t1; t++)
      for (size_t j = 0; j < offsets_.size(); j++) {
        int64 s = std::min<int64>(std::max<int64>(t + offsets_[j], 0),
                                  t_max - 1);
        std::memcpy(out->data() + static_cast<size_t>(t) * this->output_dim_ +
                        j * d,
                    in.data() + static_cast<size_t>(s) * d, sizeof(Real) * d);
      }
  });
}

template <typename Real>
void SpliceComponent<Real>::Backprop(const Mat &in, const Mat &,
                                     const Mat &out_diff, Mat *in_diff) const {
  const int32 t_max = in.rows(), d = this->input_dim_;
  in_diff->setZero(t_max, d);
  for (int32 t = 0; t < t_max; t++)
    for (size_t j = 0; j < offsets_.size(); j++) {
      int32 s = std::min(std::max(t + offsets_[j], 0), t_max - 1);
      in_diff->row(s) += out_diff.block(t, j * d, 1, d);
    }
}

template <typename Real>
void SpliceComponent<Real>::InitFromProto(ProtoLine *line, GaussRandom *) {
  std::vector<int32> offsets;
  if (line->Has("<Offsets>")) {
    std::string s = line->GetString("<Offsets>", "");
    std::istringstream is(s);
    std::string item;
    while (std::getline(is, item, ',')) {
      char *end = nullptr;
      long v = std::strtol(item.c_str(), &end, 10);
      if (item.empty() || *end != '\0')
        LK_ERR << line->where() << ": <Offsets> expects comma-separated "
               << "integers such as -1,0,1, got '" << s << "'";
      offsets.push_back(static_cast<int32>(v));
    }
  } else {
    int32 left = line->GetInt("<LeftContext>", 0),
          right = line->GetInt("<RightContext>", 0);
    if (left < 0 || right < 0)
      LK_ERR << line->where() << ": contexts must be >= 0";
    for (int32 o = -left; o <= right; o++) offsets.push_back(o);
  }
  int32 given = this->output_dim_;
  SetOffsets(offsets);
  if (given > 0 && given != this->output_dim_)
    LK_ERR << line->where() << ": <Splice> output dim " << given
           << " is not input dim x offsets = " << this->output_dim_;
}

template <typename Real>
void SpliceComponent<Real>::ReadData(std::istream &is, bool binary) {
  std::vector<int32> offsets;
  ReadIntegerVector(is, binary, &offsets);
  int32 out = this->output_dim_;
  SetOffsets(offsets);
  if (out != this->output_dim_)
    LK_ERR << "<Splice>: output dim " << out << " is not input dim "
           << this->input_dim_ << " x " << offsets.size() << " offsets";
}

template <typename Real>
void SpliceComponent<Real>::WriteData(std::ostream &os, bool binary) const {
  WriteIntegerVector(os, binary, offsets_);
}

template <typename Real>
std::string SpliceComponent<Real>::Info() const {
  std::ostringstream os;
  os << Component<Real>::Info() << ", offsets " << offsets_.front() << ".."
     << offsets_.back() << " (" << offsets_.size() << ")";
  return os.str();
}

// ---------------------------------------------------------- GlobalNormalize

template <typename Real>
GlobalNormalize<Real>::GlobalNormalize(int32 input_dim, int32 output_dim)
    : Component<Real>(input_dim, output_dim) {
  // Allocated by InitFromProto(), SetFromStats() or ReadData() (which reads
  // them), so that a model file's header alone allocates nothing.
}

template <typename Real>
void GlobalNormalize<Real>::InitFromProto(ProtoLine *, GaussRandom *) {
  mean_.setZero(this->input_dim_);
  inv_stddev_.setOnes(this->input_dim_);
}

template <typename Real>
void GlobalNormalize<Real>::Propagate(const Mat &in, Mat *out) const {
  LK_ASSERT(in.cols() == this->input_dim_);
  out->resize(in.rows(), in.cols());
  out->array() = (in.rowwise() - mean_.transpose()).array().rowwise() *
                 inv_stddev_.transpose().array();
}

template <typename Real>
void GlobalNormalize<Real>::Backprop(const Mat &, const Mat &,
                                     const Mat &out_diff, Mat *in_diff) const {
  in_diff->resize(out_diff.rows(), out_diff.cols());
  in_diff->array() = out_diff.array().rowwise() * inv_stddev_.transpose().array();
}

template <typename Real>
void GlobalNormalize<Real>::SetFromStats(const VectorD &sum,
                                         const VectorD &sum_sq, double count,
                                         double var_floor) {
  if (sum.size() != this->input_dim_ || sum_sq.size() != this->input_dim_)
    LK_ERR << "Normalisation stats have dim " << sum.size()
           << ", expected " << this->input_dim_;
  if (count <= 0) LK_ERR << "Normalisation stats from zero frames";
  VectorD mean = sum / count;
  VectorD var = (sum_sq / count).array() - mean.array().square();
  var = var.cwiseMax(var_floor);
  mean_ = mean.cast<Real>();
  inv_stddev_ = var.array().rsqrt().matrix().cast<Real>();
}

template <typename Real>
void GlobalNormalize<Real>::ReadData(std::istream &is, bool binary) {
  ExpectToken(is, binary, "<Mean>");
  ReadKaldiVector(is, binary, &mean_);
  ExpectToken(is, binary, "<InvStddev>");
  ReadKaldiVector(is, binary, &inv_stddev_);
  if (mean_.size() != this->input_dim_ ||
      inv_stddev_.size() != this->input_dim_ ||
      this->output_dim_ != this->input_dim_)
    LK_ERR << "<GlobalNormalize>: dims " << mean_.size() << ", "
           << inv_stddev_.size() << " do not match " << this->input_dim_;
  if (!mean_.allFinite() || !inv_stddev_.allFinite())
    LK_ERR << "<GlobalNormalize>: <Mean> or <InvStddev> contains NaN or "
           << "infinity";
}

template <typename Real>
void GlobalNormalize<Real>::WriteData(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "<Mean>");
  WriteKaldiVector(os, binary, mean_);
  WriteToken(os, binary, "<InvStddev>");
  WriteKaldiVector(os, binary, inv_stddev_);
}

template <typename Real>
std::string GlobalNormalize<Real>::Info() const {
  std::ostringstream os;
  os << Component<Real>::Info() << ", mean of means " << mean_.mean()
     << ", mean inv-stddev " << inv_stddev_.mean();
  return os.str();
}

// ------------------------------------------------------ simple components

namespace {
// SELU's constants, from Klambauer et al. (2017), eq. 14.
constexpr double kSeluLambda = 1.0507009873554804934193349852946;
constexpr double kSeluAlpha = 1.6732632423543772848170429916717;
}  // namespace

// Element-wise loops with a data-dependent choice: -O2's cheap cost model
// leaves them scalar, and Eigen 3.4's select() is never vectorised, so these
// few kernels ask for vectorisation explicitly.  Both arms of each choice
// are computed unconditionally (blend, not branch); GCC does that only
// without -ftrapping-math, which these kernels do not need (no FP traps are
// enabled anywhere).  Without it the loop stays scalar and mispredicts a
// branch on every other element: 5% of a training epoch of the paper's AM.
#pragma GCC push_options
#pragma GCC optimize("tree-vectorize", "vect-cost-model=dynamic", \
                     "no-trapping-math")
template <typename Real>
static void SeluDerivKernel(const Real *__restrict out,
                            const Real *__restrict out_diff,
                            Real *__restrict in_diff, Eigen::Index n) {
  const Real lambda = kSeluLambda, la = kSeluLambda * kSeluAlpha;
  // For x <= 0 the derivative lambda * alpha * exp(x) equals out + la.
  for (Eigen::Index i = 0; i < n; i++)
    in_diff[i] = out_diff[i] * (out[i] > 0 ? lambda : out[i] + la);
}

template <typename Real>
static void ReluDerivKernel(const Real *__restrict out,
                            const Real *__restrict out_diff,
                            Real *__restrict in_diff, Eigen::Index n) {
  for (Eigen::Index i = 0; i < n; i++)
    in_diff[i] = out[i] > 0 ? out_diff[i] : Real(0);
}
#pragma GCC pop_options

template <typename Real>
void SeluComponent<Real>::Propagate(const Mat &in, Mat *out) const {
  const Real lambda = kSeluLambda, la = kSeluLambda * kSeluAlpha;
  typedef Eigen::Array<Real, Eigen::Dynamic, 1> Flat;
  out->resize(in.rows(), in.cols());
  const int64 cols = in.cols();
  ParallelRows(in.rows(), cols, [&](int64 r0, int64 r1) {
    Eigen::Map<const Flat> x(in.data() + r0 * cols, (r1 - r0) * cols);
    Eigen::Map<Flat> y(out->data() + r0 * cols, (r1 - r0) * cols);
    // Branch-free: for x > 0 the exp term is la * (exp(0) - 1) = 0, and for
    // x <= 0 the linear term is 0; min(x, 0) also keeps exp() finite.
    y = lambda * x.max(Real(0)) + la * (x.min(Real(0)).exp() - Real(1));
  });
}

template <typename Real>
void SeluComponent<Real>::Backprop(const Mat &, const Mat &out,
                                   const Mat &out_diff, Mat *in_diff) const {
  in_diff->resize(out.rows(), out.cols());
  const Real *y = out.data(), *dy = out_diff.data();
  Real *dx = in_diff->data();
  ParallelElements(out.size(), [&](int64 b, int64 e) {
    SeluDerivKernel(y + b, dy + b, dx + b, e - b);
  });
}

template <typename Real>
void SigmoidComponent<Real>::Propagate(const Mat &in, Mat *out) const {
  out->resize(in.rows(), in.cols());
  out->array() = (Real(1) + (-in.array()).exp()).inverse();
}

template <typename Real>
void SigmoidComponent<Real>::Backprop(const Mat &, const Mat &out,
                                      const Mat &out_diff,
                                      Mat *in_diff) const {
  in_diff->resize(out.rows(), out.cols());
  in_diff->array() = out_diff.array() * out.array() * (Real(1) - out.array());
}

template <typename Real>
void TanhComponent<Real>::Propagate(const Mat &in, Mat *out) const {
  out->resize(in.rows(), in.cols());
  out->array() = in.array().tanh();
}

template <typename Real>
void TanhComponent<Real>::Backprop(const Mat &, const Mat &out,
                                   const Mat &out_diff, Mat *in_diff) const {
  in_diff->resize(out.rows(), out.cols());
  in_diff->array() = out_diff.array() * (Real(1) - out.array().square());
}

template <typename Real>
void RectifiedLinearComponent<Real>::Propagate(const Mat &in, Mat *out) const {
  out->resize(in.rows(), in.cols());
  out->array() = in.array().max(Real(0));
}

template <typename Real>
void RectifiedLinearComponent<Real>::Backprop(const Mat &, const Mat &out,
                                              const Mat &out_diff,
                                              Mat *in_diff) const {
  in_diff->resize(out.rows(), out.cols());
  ReluDerivKernel(out.data(), out_diff.data(), in_diff->data(), out.size());
}

template <typename Real>
void SoftmaxComponent<Real>::Propagate(const Mat &in, Mat *out) const {
  typedef Eigen::Array<Real, 1, Eigen::Dynamic> RowArray;
  out->resize(in.rows(), in.cols());
  // Row by row on contiguous memory, so every step is one vectorised pass.
  ParallelRows(in.rows(), in.cols(), [&](int64 r0, int64 r1) {
    for (int64 r = r0; r < r1; r++) {
      Eigen::Map<const RowArray> x(in.data() + r * in.cols(), in.cols());
      Eigen::Map<RowArray> y(out->data() + r * in.cols(), in.cols());
      y = (x - x.maxCoeff()).exp();
      y *= Real(1) / y.sum();
    }
  });
}

template <typename Real>
void SoftmaxComponent<Real>::Backprop(const Mat &, const Mat &out,
                                      const Mat &out_diff,
                                      Mat *in_diff) const {
  Eigen::Array<Real, Eigen::Dynamic, 1> dot =
      (out_diff.array() * out.array()).rowwise().sum();
  in_diff->resize(out.rows(), out.cols());
  in_diff->array() = out.array() * (out_diff.array().colwise() - dot);
}

template <typename Real>
void LogSoftmaxComponent<Real>::Propagate(const Mat &in, Mat *out) const {
  typedef Eigen::Array<Real, 1, Eigen::Dynamic> RowArray;
  out->resize(in.rows(), in.cols());
  ParallelRows(in.rows(), in.cols(), [&](int64 r0, int64 r1) {
    for (int64 r = r0; r < r1; r++) {
      Eigen::Map<const RowArray> x(in.data() + r * in.cols(), in.cols());
      Eigen::Map<RowArray> y(out->data() + r * in.cols(), in.cols());
      y = x - x.maxCoeff();
      y -= std::log(y.exp().sum());
    }
  });
}

template <typename Real>
void LogSoftmaxComponent<Real>::Backprop(const Mat &, const Mat &out,
                                         const Mat &out_diff,
                                         Mat *in_diff) const {
  Eigen::Array<Real, Eigen::Dynamic, 1> sum = out_diff.array().rowwise().sum();
  in_diff->resize(out.rows(), out.cols());
  in_diff->array() =
      out_diff.array() - out.array().exp().colwise() * sum;
}

#define LK_INSTANTIATE_(Class) \
  template class Class<float>; \
  template class Class<double>;
LK_INSTANTIATE_(Component)
LK_INSTANTIATE_(UpdatableComponent)
LK_INSTANTIATE_(AffineComponent)
LK_INSTANTIATE_(TimeFreqConvolution)
LK_INSTANTIATE_(SpliceComponent)
LK_INSTANTIATE_(GlobalNormalize)
LK_INSTANTIATE_(SeluComponent)
LK_INSTANTIATE_(SigmoidComponent)
LK_INSTANTIATE_(TanhComponent)
LK_INSTANTIATE_(RectifiedLinearComponent)
LK_INSTANTIATE_(SoftmaxComponent)
LK_INSTANTIATE_(LogSoftmaxComponent)
#undef LK_INSTANTIATE_

}  // namespace lipkit
