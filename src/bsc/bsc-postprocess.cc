// bsc/bsc-postprocess.cc
//
// The whole-utterance functions and the online class compute every output
// value with the same kernels (WindowValue) on the same window contents in
// the same order, which is what makes their results bit-identical.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-postprocess.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "base/log.h"
#include "util/option-ranges.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

void BscPostprocessOptions::Register(OptionsItf *opts) {
  opts->Register("median-window", &median_window,
                 "Length in frames of the moving median (odd; 1 = off)");
  opts->Register("bias-window", &bias_window,
                 "Length in frames of the moving minimum used for bias "
                 "normalisation (0 = no bias normalisation)");
  opts->Register("bias-average-window", &bias_average_window,
                 "Length in frames of the moving mean of the minima that is "
                 "subtracted (1 = subtract the moving minimum itself; 0 = "
                 "the utterance mean of the minima, whole utterances only)");
  opts->Register("bias-centered", &bias_centered,
                 "Centre the bias windows on the frame (false: windows end "
                 "at the frame, no look-ahead)");
  opts->Register("global-scale", &global_scale,
                 "Factor applied to every coefficient after bias removal");
  opts->Register("extra-scale", &extra_scale,
                 "Further factor for the coefficients in --extra-scale-names");
  opts->Register("extra-scale-names", &extra_scale_names,
                 "Comma-separated blendshape names that get --extra-scale");
  opts->Register("scales-file", &scales_file,
                 "Optional file of 'name factor' lines: further per-"
                 "coefficient factors (they multiply the others)");
  opts->Register("clamp", &clamp,
                 "Clamp the output to [--clamp-min, --clamp-max]");
  opts->Register("clamp-min", &clamp_min, "Lower clamp bound");
  opts->Register("clamp-max", &clamp_max, "Upper clamp bound");
}

void BscPostprocessOptions::Validate() const {
  if (median_window < 1 || median_window % 2 == 0)
    LK_ERR << "--median-window must be an odd number >= 1, got "
           << median_window;
  if (bias_window < 0)
    LK_ERR << "--bias-window must be >= 0, got " << bias_window;
  if (bias_average_window < 0)
    LK_ERR << "--bias-average-window must be >= 0, got " << bias_average_window;
  if (!std::isfinite(global_scale) || !std::isfinite(extra_scale))
    LK_ERR << "--global-scale and --extra-scale must be finite";
  // Stated ranges: windows up to an hour at 1000 frames per second (the
  // window arithmetic is int32), factors and bounds finite.
  CheckIntOption("median-window", median_window, 1, 3600001);
  CheckIntOption("bias-window", bias_window, 0, 3600000);
  CheckIntOption("bias-average-window", bias_average_window, 0, 3600000);
  CheckRealOption("global-scale", global_scale, -1.0e6, 1.0e6);
  CheckRealOption("extra-scale", extra_scale, -1.0e6, 1.0e6);
  CheckRealOption("clamp-min", clamp_min, -1.0e6, 1.0e6);
  CheckRealOption("clamp-max", clamp_max, -1.0e6, 1.0e6);
  if (clamp && !(clamp_min <= clamp_max))
    LK_ERR << "--clamp-min (" << clamp_min << ") must not exceed --clamp-max ("
           << clamp_max << ")";
}

std::string BscPostprocessOptions::ToString() const {
  std::ostringstream os;
  os << "--median-window=" << median_window << " --bias-window=" << bias_window
     << " --bias-average-window=" << bias_average_window
     << " --bias-centered=" << (bias_centered ? "true" : "false")
     << " --global-scale=" << global_scale << " --extra-scale=" << extra_scale
     << " --extra-scale-names=" << extra_scale_names
     << " --scales-file=" << scales_file
     << " --clamp=" << (clamp ? "true" : "false")
     << " --clamp-min=" << clamp_min << " --clamp-max=" << clamp_max;
  return os.str();
}

VectorD ComputeBscScales(const BscPostprocessOptions &opts,
                         const BscNames &names) {
  VectorD scales = VectorD::Constant(names.Dim(), opts.global_scale);
  for (int32 j : names.Indices(SplitNameList(opts.extra_scale_names),
                               "--extra-scale-names"))
    scales(j) *= opts.extra_scale;
  if (!opts.scales_file.empty()) {
    std::string where = PrintableRxfilename(opts.scales_file);
    std::istringstream is(ReadWholeFile(opts.scales_file));
    std::string line;
    std::map<std::string, int32> seen;
    int32 line_no = 0;
    while (std::getline(is, line)) {
      ++line_no;
      size_t hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      std::vector<std::string> f;
      SplitStringToVector(line, " \t\r", true, &f);
      if (f.empty()) continue;
      double factor;
      if (f.size() != 2 || !ConvertStringToReal(f[1], &factor) ||
          !std::isfinite(factor))
        LK_ERR << where << ":" << line_no
               << ": expected 'name factor' with a finite factor, got '" << line
               << "'";
      if (seen.count(f[0]))
        LK_ERR << where << ":" << line_no << ": '" << f[0]
               << "' already given on line " << seen[f[0]];
      seen[f[0]] = line_no;
      std::ostringstream what;
      what << where << ":" << line_no;
      scales(names.IndexOrError(f[0], what.str())) *= factor;
    }
  }
  return scales;
}

WindowExtent CenteredWindow(int32 length) {
  LK_ASSERT(length >= 1);
  WindowExtent e;
  e.back = length / 2;
  e.ahead = length - 1 - e.back;
  return e;
}

WindowExtent TrailingWindow(int32 length) {
  LK_ASSERT(length >= 1);
  WindowExtent e;
  e.back = length - 1;
  e.ahead = 0;
  return e;
}

namespace {

// The value of one filter over one window (`vals` may be reordered).
float WindowValue(MovingFilterKind kind, std::vector<float> *vals) {
  switch (kind) {
    case MovingFilterKind::kMedian: {
      auto mid = vals->begin() + vals->size() / 2;
      std::nth_element(vals->begin(), mid, vals->end());
      return *mid;
    }
    case MovingFilterKind::kMinimum:
      return *std::min_element(vals->begin(), vals->end());
    case MovingFilterKind::kMean: {
      double sum = 0.0;  // in window order, the same in both code paths
      for (float v : *vals) sum += v;
      return static_cast<float>(sum / static_cast<double>(vals->size()));
    }
  }
  return 0.0f;
}

float Finalise(float smoothed, float bias, double scale,
               const BscPostprocessOptions &opts) {
  float v = static_cast<float>(
      (static_cast<double>(smoothed) - static_cast<double>(bias)) * scale);
  if (opts.clamp) v = std::min(std::max(v, opts.clamp_min), opts.clamp_max);
  return v;
}

void MovingFilter(MovingFilterKind kind, const MatrixF &in, WindowExtent extent,
                  MatrixF *out) {
  LK_ASSERT(out != &in);
  const int64 num_frames = in.rows();
  out->resize(in.rows(), in.cols());
  std::vector<float> vals(extent.back + extent.ahead + 1);
  for (int64 j = 0; j < in.cols(); ++j) {
    for (int64 t = 0; t < num_frames; ++t) {
      for (size_t k = 0; k < vals.size(); ++k) {
        int64 s = t - extent.back + static_cast<int64>(k);
        s = std::min(std::max<int64>(s, 0), num_frames - 1);
        vals[k] = in(s, j);
      }
      (*out)(t, j) = WindowValue(kind, &vals);
    }
  }
}

void CheckFinite(const float *data, int64 n) {
  for (int64 i = 0; i < n; ++i)
    if (!std::isfinite(data[i]))
      LK_ERR << "BSC input holds a non-finite value (" << data[i] << ")";
}

}  // namespace

void MovingMedian(const MatrixF &in, WindowExtent extent, MatrixF *out) {
  MovingFilter(MovingFilterKind::kMedian, in, extent, out);
}
void MovingMinimum(const MatrixF &in, WindowExtent extent, MatrixF *out) {
  MovingFilter(MovingFilterKind::kMinimum, in, extent, out);
}
void MovingMean(const MatrixF &in, WindowExtent extent, MatrixF *out) {
  MovingFilter(MovingFilterKind::kMean, in, extent, out);
}

void PostprocessBsc(const BscPostprocessOptions &opts, const VectorD &scales,
                    const MatrixF &in, MatrixF *out) {
  opts.Validate();
  if (scales.size() != in.cols())
    LK_ERR << "BSC matrix has " << in.cols() << " columns but " << scales.size()
           << " scale factors (names) were given";
  CheckFinite(in.data(), in.size());
  MatrixF smoothed;
  MovingMedian(in, CenteredWindow(opts.median_window), &smoothed);
  MatrixF bias = MatrixF::Zero(in.rows(), in.cols());
  if (opts.bias_window > 0 && in.rows() > 0) {
    auto extent = [&](int32 len) {
      return opts.bias_centered ? CenteredWindow(len) : TrailingWindow(len);
    };
    MatrixF minima;
    MovingMinimum(smoothed, extent(opts.bias_window), &minima);
    if (opts.bias_average_window > 0) {
      MovingMean(minima, extent(opts.bias_average_window), &bias);
    } else {
      for (int64 j = 0; j < in.cols(); ++j) {
        double sum = 0.0;
        for (int64 t = 0; t < in.rows(); ++t) sum += minima(t, j);
        bias.col(j).setConstant(
            static_cast<float>(sum / static_cast<double>(in.rows())));
      }
    }
  }
  out->resize(in.rows(), in.cols());
  for (int64 t = 0; t < in.rows(); ++t)
    for (int64 j = 0; j < in.cols(); ++j)
      (*out)(t, j) = Finalise(smoothed(t, j), bias(t, j), scales(j), opts);
}

// ---------------------------------------------------------------------------
// OnlineBscPostprocessor

void OnlineBscPostprocessor::Stage::Accept(const VectorF &frame,
                                           std::deque<VectorF> *out) {
  LK_ASSERT(!finished_);
  buf_.push_back(frame);
  ++num_in_;
  Emit(out);
}

void OnlineBscPostprocessor::Stage::Finish(std::deque<VectorF> *out) {
  finished_ = true;
  Emit(out);
}

void OnlineBscPostprocessor::Stage::Reset() {
  buf_.clear();
  first_ = num_in_ = num_out_ = 0;
  finished_ = false;
}

void OnlineBscPostprocessor::Stage::Emit(std::deque<VectorF> *out) {
  std::vector<float> vals(extent_.back + extent_.ahead + 1);
  // Frame t is due once frame t + ahead exists, or when the input ended
  // (then indices past the end read the last frame, as offline).
  while (num_out_ < num_in_ &&
         (finished_ || num_out_ + extent_.ahead < num_in_)) {
    const int64 t = num_out_;
    const int64 dim = buf_.front().size();
    VectorF o(dim);
    for (int64 j = 0; j < dim; ++j) {
      for (size_t k = 0; k < vals.size(); ++k) {
        int64 s = t - extent_.back + static_cast<int64>(k);
        s = std::min(std::max<int64>(s, 0), num_in_ - 1);
        vals[k] = buf_[s - first_](j);
      }
      o(j) = WindowValue(kind_, &vals);
    }
    out->push_back(std::move(o));
    ++num_out_;
    // Keep frame 0 while windows still reach before the start (edge copy).
    while (first_ < num_out_ - extent_.back && first_ + 1 < num_in_) {
      buf_.pop_front();
      ++first_;
    }
  }
}

OnlineBscPostprocessor::OnlineBscPostprocessor(
    const BscPostprocessOptions &opts, const VectorD &scales)
    : opts_(opts),
      scales_(scales),
      median_(MovingFilterKind::kMedian,
              CenteredWindow(std::max(opts.median_window, 1))),
      minimum_(MovingFilterKind::kMinimum,
               opts.bias_centered
                   ? CenteredWindow(std::max(opts.bias_window, 1))
                   : TrailingWindow(std::max(opts.bias_window, 1))),
      mean_(MovingFilterKind::kMean,
            opts.bias_centered
                ? CenteredWindow(std::max(opts.bias_average_window, 1))
                : TrailingWindow(std::max(opts.bias_average_window, 1))) {
  opts_.Validate();
  if (opts_.bias_window > 0 && opts_.bias_average_window == 0)
    LK_ERR << "--bias-average-window=0 (the utterance mean) needs the whole "
              "utterance and has no streaming form";
  delay_ = CenteredWindow(opts_.median_window).ahead;
  if (opts_.bias_window > 0) {
    auto extent = [&](int32 len) {
      return opts_.bias_centered ? CenteredWindow(len) : TrailingWindow(len);
    };
    delay_ += extent(opts_.bias_window).ahead +
              extent(opts_.bias_average_window).ahead;
  }
}

void OnlineBscPostprocessor::AcceptFrame(const VectorF &frame) {
  if (frame.size() != scales_.size())
    LK_ERR << "BSC frame has dimension " << frame.size() << ", expected "
           << scales_.size();
  CheckFinite(frame.data(), frame.size());
  std::deque<VectorF> med;
  median_.Accept(frame, &med);
  for (VectorF &m : med) {
    if (opts_.bias_window > 0) minimum_.Accept(m, &minima_);
    smoothed_.push_back(std::move(m));
  }
  if (opts_.bias_window > 0) {
    for (VectorF &mn : minima_) mean_.Accept(mn, &bias_);
    minima_.clear();
  }
  Combine();
}

void OnlineBscPostprocessor::InputFinished() {
  std::deque<VectorF> med;
  median_.Finish(&med);
  for (VectorF &m : med) {
    if (opts_.bias_window > 0) minimum_.Accept(m, &minima_);
    smoothed_.push_back(std::move(m));
  }
  if (opts_.bias_window > 0) {
    minimum_.Finish(&minima_);
    for (VectorF &mn : minima_) mean_.Accept(mn, &bias_);
    minima_.clear();
    mean_.Finish(&bias_);
  }
  Combine();
  LK_ASSERT(smoothed_.empty() && bias_.empty());
}

void OnlineBscPostprocessor::Combine() {
  const bool use_bias = opts_.bias_window > 0;
  while (!smoothed_.empty() && (!use_bias || !bias_.empty())) {
    const VectorF &m = smoothed_.front();
    VectorF o(m.size());
    for (int64 j = 0; j < m.size(); ++j)
      o(j) =
          Finalise(m(j), use_bias ? bias_.front()(j) : 0.0f, scales_(j), opts_);
    ready_.push_back(std::move(o));
    smoothed_.pop_front();
    if (use_bias) bias_.pop_front();
  }
}

bool OnlineBscPostprocessor::GetFrame(VectorF *frame) {
  if (ready_.empty()) return false;
  *frame = std::move(ready_.front());
  ready_.pop_front();
  return true;
}

void OnlineBscPostprocessor::Reset() {
  median_.Reset();
  minimum_.Reset();
  mean_.Reset();
  smoothed_.clear();
  minima_.clear();
  bias_.clear();
  ready_.clear();
}

}  // namespace lipkit
