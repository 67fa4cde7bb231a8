// feat/feature-functions.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/feature-functions.h"

#include <cmath>

#include "base/log.h"
#include "util/text-utils.h"

namespace lipkit {

void DeltaFeaturesOptions::Register(OptionsItf *opts) {
  opts->Register("delta-order", &order, "Order of delta computation");
  opts->Register("delta-window", &window,
                 "Parameter controlling window for delta computation (actual "
                 "window size for each delta order is 1 + 2*delta-window-size)");
}

void DeltaFeaturesOptions::Validate() const {
  if (order < 0 || order > 4)
    LK_ERR << "--delta-order must be in [0, 4], got " << order;
  if (window < 1 || window > 1000)
    LK_ERR << "--delta-window must be in [1, 1000], got " << window;
}

std::vector<std::vector<float>> DeltaScales(const DeltaFeaturesOptions &opts) {
  opts.Validate();
  std::vector<std::vector<float>> scales(opts.order + 1);
  scales[0] = {1.0f};
  for (int32 i = 1; i <= opts.order; i++) {
    const std::vector<float> &prev = scales[i - 1];
    std::vector<float> &cur = scales[i];
    const int32 w = opts.window;
    const int32 prev_offset = (static_cast<int32>(prev.size()) - 1) / 2;
    const int32 cur_offset = prev_offset + w;
    cur.assign(prev.size() + 2 * w, 0.0f);
    float normalizer = 0.0f;
    for (int32 j = -w; j <= w; j++) {
      normalizer += j * j;
      for (int32 k = -prev_offset; k <= prev_offset; k++)
        cur[j + k + cur_offset] += static_cast<float>(j) * prev[k + prev_offset];
    }
    // Kaldi scales by a float 1 / normalizer.
    const float inv = static_cast<float>(1.0 / normalizer);
    for (float &c : cur) c *= inv;
  }
  return scales;
}

void ComputeDeltas(const DeltaFeaturesOptions &opts, const MatrixF &in,
                   MatrixF *out) {
  const std::vector<std::vector<float>> scales = DeltaScales(opts);
  const int64 T = in.rows();
  const int32 D = static_cast<int32>(in.cols());
  out->setZero(T, static_cast<int64>(D) * (opts.order + 1));
  for (int64 t = 0; t < T; t++) {
    float *o = out->row(t).data();
    for (int32 i = 0; i <= opts.order; i++) {
      const std::vector<float> &s = scales[i];
      const int32 max_offset = (static_cast<int32>(s.size()) - 1) / 2;
      float *oi = o + static_cast<size_t>(i) * D;
      for (int32 j = -max_offset; j <= max_offset; j++) {
        const int64 f = std::min<int64>(std::max<int64>(t + j, 0), T - 1);
        const float scale = s[j + max_offset];
        if (scale == 0.0f) continue;
        const float *x = in.row(f).data();
        // Kaldi adds with BLAS axpy, whose kernels fuse the multiply-add.
        for (int32 d = 0; d < D; d++) oi[d] = std::fma(scale, x[d], oi[d]);
      }
    }
  }
}

void SpliceFrames(const MatrixF &in, int32 left, int32 right, MatrixF *out) {
  if (left < 0 || right < 0)
    LK_ERR << "Context must be >= 0, got left " << left << ", right " << right;
  const int64 T = in.rows();
  const int32 D = static_cast<int32>(in.cols());
  const int32 n = left + 1 + right;
  out->resize(T, static_cast<int64>(D) * n);
  for (int64 t = 0; t < T; t++)
    for (int32 j = -left; j <= right; j++) {
      const int64 f = std::min<int64>(std::max<int64>(t + j, 0), T - 1);
      out->block(t, static_cast<int64>(j + left) * D, 1, D) = in.row(f);
    }
}

void AccCmvnStats(const MatrixF &feats, MatrixD *stats) {
  const int32 D = static_cast<int32>(feats.cols());
  if (stats->rows() != 2 || stats->cols() != D + 1)
    LK_ERR << "CMVN stats are " << stats->rows() << " x " << stats->cols()
           << ", features have dimension " << D << " (expected 2 x " << D + 1
           << ")";
  double *mean = stats->row(0).data(), *var = stats->row(1).data();
  for (int64 t = 0; t < feats.rows(); t++) {
    const float *x = feats.row(t).data();
    for (int32 d = 0; d < D; d++) {
      mean[d] += x[d];
      // The square is taken in float, as Kaldi does, then summed in double.
      var[d] += x[d] * x[d];
    }
    mean[D] += 1.0;
  }
}

void ApplyCmvn(const MatrixD &stats, bool norm_vars, MatrixF *feats) {
  const int32 dim = static_cast<int32>(stats.cols()) - 1;
  if (stats.rows() < 1 || stats.rows() > 2 || feats->cols() != dim)
    LK_ERR << "Dimension mismatch: CMVN stats are " << stats.rows() << " x "
           << stats.cols() << ", features " << feats->rows() << " x "
           << feats->cols();
  if (stats.rows() == 1 && norm_vars)
    LK_ERR << "Variance normalization requested but the stats have no "
              "variance row";
  const double count = stats(0, dim);
  if (count < 1.0)
    LK_ERR << "Insufficient stats for cepstral mean and variance "
              "normalization: count = " << count;
  std::vector<float> offset(dim), scale(dim, 1.0f);
  if (!norm_vars) {
    const float alpha = static_cast<float>(-1.0 / count);
    for (int32 d = 0; d < dim; d++)
      offset[d] = static_cast<float>(alpha * stats(0, d));
  } else {
    for (int32 d = 0; d < dim; d++) {
      const double mean = stats(0, d) / count;
      double var = stats(1, d) / count - mean * mean;
      const double floor = 1.0e-20;
      if (var < floor) {
        LK_WARN << "Flooring cepstral variance from " << var << " to " << floor;
        var = floor;
      }
      const double s = 1.0 / std::sqrt(var);
      if (s != s || 1 / s == 0.0)
        LK_ERR << "NaN or infinity in cepstral mean/variance computation";
      offset[d] = static_cast<float>(-(mean * s));
      scale[d] = static_cast<float>(s);
    }
  }
  for (int64 t = 0; t < feats->rows(); t++) {
    float *x = feats->row(t).data();
    if (norm_vars)
      for (int32 d = 0; d < dim; d++) x[d] *= scale[d];
    for (int32 d = 0; d < dim; d++) x[d] += offset[d];
  }
}

void SubsampleFeats(const MatrixF &in, int32 n, int32 offset, MatrixF *out) {
  if (n == 0) LK_ERR << "--n must not be 0";
  if (offset < 0) LK_ERR << "--offset must be >= 0, got " << offset;
  if (n < 0) {
    const int32 r = -n;
    out->resize(in.rows() * r, in.cols());
    for (int64 t = 0; t < in.rows(); t++)
      for (int32 k = 0; k < r; k++) out->row(t * r + k) = in.row(t);
    return;
  }
  int64 count = 0;
  for (int64 k = offset; k < in.rows(); k += n) count++;
  out->resize(count, in.cols());
  int64 i = 0;
  for (int64 k = offset; k < in.rows(); k += n) out->row(i++) = in.row(k);
}

std::vector<int32> ParseColumnList(const std::string &list) {
  std::vector<std::string> parts;
  SplitStringToVector(list, ",", true, &parts);
  if (parts.empty()) LK_ERR << "Empty column list '" << list << "'";
  std::vector<int32> cols;
  for (const std::string &p : parts) {
    const size_t dash = p.find('-');
    int32 a, b;
    if (dash == std::string::npos) {
      if (!ConvertStringToInteger(p, &a) || a < 0)
        LK_ERR << "Bad column '" << p << "' in list '" << list << "'";
      b = a;
    } else if (!ConvertStringToInteger(p.substr(0, dash), &a) ||
               !ConvertStringToInteger(p.substr(dash + 1), &b) || a < 0 ||
               b < a) {
      LK_ERR << "Bad column range '" << p << "' in list '" << list
             << "' (expected e.g. 0-12)";
    }
    for (int32 c = a; c <= b; c++) cols.push_back(c);
  }
  return cols;
}

void SelectColumns(const MatrixF &in, const std::vector<int32> &cols,
                   MatrixF *out) {
  out->resize(in.rows(), static_cast<int64>(cols.size()));
  for (size_t j = 0; j < cols.size(); j++) {
    if (cols[j] >= in.cols())
      LK_ERR << "Column " << cols[j] << " selected but the features have "
             << in.cols() << " columns";
    out->col(j) = in.col(cols[j]);
  }
}

void PasteFeats(const std::vector<const MatrixF *> &in, int32 tolerance,
                MatrixF *out) {
  LK_ASSERT(!in.empty());
  int64 min_len = in[0]->rows(), max_len = in[0]->rows(), dim = 0;
  for (const MatrixF *m : in) {
    min_len = std::min<int64>(min_len, m->rows());
    max_len = std::max<int64>(max_len, m->rows());
    dim += m->cols();
  }
  if (max_len - min_len > tolerance)
    LK_ERR << "Lengths differ by " << max_len - min_len << " frames ("
           << min_len << " to " << max_len << "), more than --length-tolerance="
           << tolerance;
  out->resize(min_len, dim);
  int64 c = 0;
  for (const MatrixF *m : in) {
    out->block(0, c, min_len, m->cols()) = m->topRows(min_len);
    c += m->cols();
  }
}

void TransformFeats(const MatrixF &transform, const MatrixF &in, MatrixF *out) {
  const int64 D = in.cols();
  if (transform.cols() != D && transform.cols() != D + 1)
    LK_ERR << "Transform is " << transform.rows() << " x " << transform.cols()
           << " but the features have dimension " << D << " (expected "
           << D << " or " << D + 1 << " columns)";
  // Accumulated in double: Kaldi's float BLAS rounds within 1e-6 of it.
  const MatrixD lin = transform.leftCols(D).cast<double>();
  MatrixD y = in.cast<double>() * lin.transpose();
  if (transform.cols() == D + 1)
    y.rowwise() += transform.col(D).cast<double>().transpose();
  *out = y.cast<float>();
}

}  // namespace lipkit
