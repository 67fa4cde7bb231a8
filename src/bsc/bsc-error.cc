// bsc/bsc-error.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-error.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "base/log.h"

namespace lipkit {

BscErrorAccumulator::BscErrorAccumulator(
    const BscNames &ref_names, const BscNames &hyp_names,
    const std::vector<std::string> &score_names)
    : names_(score_names.empty() ? hyp_names.Names() : score_names),
      ref_dim_(ref_names.Dim()),
      hyp_dim_(hyp_names.Dim()) {
  ref_cols_ =
      ref_names.Indices(names_, "reference names (" + ref_names.Source() + ")");
  hyp_cols_ = hyp_names.Indices(
      names_, "prediction names (" + hyp_names.Source() + ")");
  sum_abs_.assign(names_.size(), 0.0);
}

int64 BscErrorAccumulator::Accumulate(const MatrixF &ref, const MatrixF &hyp,
                                      int32 length_tolerance, double *utt_mae) {
  if (ref.cols() != ref_dim_)
    LK_ERR << "reference has " << ref.cols() << " columns, expected "
           << ref_dim_ << " (one per name)";
  if (hyp.cols() != hyp_dim_)
    LK_ERR << "prediction has " << hyp.cols() << " columns, expected "
           << hyp_dim_ << " (one per name)";
  if (std::llabs(static_cast<long long>(ref.rows() - hyp.rows())) >
      length_tolerance)
    LK_ERR << "reference has " << ref.rows() << " frames, prediction "
           << hyp.rows()
           << " (more than --length-tolerance=" << length_tolerance
           << " apart)";
  const int64 n = std::min(ref.rows(), hyp.rows());
  std::vector<double> sums(names_.size(), 0.0);
  for (int64 t = 0; t < n; ++t) {
    for (size_t k = 0; k < names_.size(); ++k) {
      float r = ref(t, ref_cols_[k]), h = hyp(t, hyp_cols_[k]);
      if (!std::isfinite(r) || !std::isfinite(h))
        LK_ERR << "non-finite value at frame " << t << ", coefficient "
               << names_[k] << " (reference " << r << ", prediction " << h
               << ")";
      sums[k] += std::fabs(static_cast<double>(r) - static_cast<double>(h));
    }
  }
  double total = 0.0;
  for (size_t k = 0; k < names_.size(); ++k) {
    sum_abs_[k] += sums[k];
    total += sums[k];
  }
  num_frames_ += n;
  if (utt_mae)
    *utt_mae = (n > 0 && !names_.empty())
                   ? total / (static_cast<double>(n) * names_.size())
                   : 0.0;
  return n;
}

double BscErrorAccumulator::Mae(int32 k) const {
  return num_frames_ ? sum_abs_.at(k) / static_cast<double>(num_frames_) : 0.0;
}

double BscErrorAccumulator::OverallMae() const {
  if (num_frames_ == 0 || names_.empty()) return 0.0;
  double total = 0.0;
  for (double s : sum_abs_) total += s;
  return total / (static_cast<double>(num_frames_) * names_.size());
}

void BscErrorAccumulator::PrintTable(std::ostream &os) const {
  char buf[64];
  os << "# coefficient mae (" << num_frames_ << " frames)\n";
  for (int32 k = 0; k < NumScored(); ++k) {
    std::snprintf(buf, sizeof(buf), "%.6f", Mae(k));
    os << names_[k] << ' ' << buf << '\n';
  }
  std::snprintf(buf, sizeof(buf), "%.6f", OverallMae());
  os << "OVERALL " << buf << '\n';
}

}  // namespace lipkit
