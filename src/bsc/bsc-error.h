// bsc/bsc-error.h -- mean absolute error between reference and predicted
// BSCs, overall and per coefficient (the paper's Table 2 metric).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BSC_BSC_ERROR_H_
#define LIPKIT_BSC_BSC_ERROR_H_

#include <ostream>
#include <string>
#include <vector>

#include "base/types.h"
#include "bsc/bsc-names.h"
#include "matrix/matrix-common.h"

namespace lipkit {

/// Accumulates |ref - hyp| over frames of many utterances, for the
/// coefficients chosen by name.  Columns are matched by name, so a 32-column
/// prediction can be scored against 51-column ground truth.
class BscErrorAccumulator {
 public:
  /// `ref_names` and `hyp_names` label the columns of the two archives;
  /// `score_names` are the coefficients to score (empty: every name of
  /// `hyp_names`).  Throws when a scored name is missing from either side.
  BscErrorAccumulator(const BscNames &ref_names, const BscNames &hyp_names,
                      const std::vector<std::string> &score_names);

  /// Adds one utterance.  Both matrices must have the column counts of their
  /// names; if the frame counts differ by at most `length_tolerance` the
  /// shorter length is scored, otherwise it throws (and adds nothing).
  /// Throws on NaN.  Returns the number of frames scored; `utt_mae`, if
  /// given, gets this utterance's MAE over its frames and scored columns.
  int64 Accumulate(const MatrixF &ref, const MatrixF &hyp,
                   int32 length_tolerance, double *utt_mae = nullptr);

  int64 NumFrames() const { return num_frames_; }
  int32 NumScored() const { return static_cast<int32>(names_.size()); }
  const std::vector<std::string> &ScoredNames() const { return names_; }
  /// Mean absolute error of scored coefficient k over all frames.
  double Mae(int32 k) const;
  /// Mean over frames and scored coefficients.
  double OverallMae() const;

  /// "name mae" lines, one per scored coefficient, then "OVERALL mae", with
  /// a '#' header line; 6 decimals.
  void PrintTable(std::ostream &os) const;

 private:
  std::vector<std::string> names_;
  std::vector<int32> ref_cols_, hyp_cols_;
  int32 ref_dim_, hyp_dim_;
  std::vector<double> sum_abs_;
  int64 num_frames_ = 0;
};

}  // namespace lipkit

#endif  // LIPKIT_BSC_BSC_ERROR_H_
