// matrix/matrix-compare.h -- element-wise comparison of two matrices.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_MATRIX_MATRIX_COMPARE_H_
#define LIPKIT_MATRIX_MATRIX_COMPARE_H_

#include "matrix/matrix-common.h"

namespace lipkit {

/// Differences between a reference matrix a and a test matrix b of the
/// same size.
struct MatrixDiff {
  double max_abs = 0.0;   ///< max |a - b|
  double max_rel = 0.0;   ///< max |a - b| / max(|a|, |b|), 0 where both are 0
  double rel_norm = 0.0;  ///< ||a - b||_F / ||a||_F (Kaldi's compare-feats)
  int64 nan_mismatch = 0; ///< elements NaN in one matrix only
  int32 worst_row = -1, worst_col = -1;  ///< where max_abs occurs
};

/// Compares equal-sized matrices (checked by the caller).  NaN in both at
/// the same place counts as equal; NaN in one only is a mismatch; equal
/// infinities count as equal.
MatrixDiff CompareMatrices(const MatrixF &a, const MatrixF &b);

}  // namespace lipkit

#endif  // LIPKIT_MATRIX_MATRIX_COMPARE_H_
