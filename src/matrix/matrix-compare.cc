// matrix/matrix-compare.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "matrix/matrix-compare.h"

#include <cmath>

#include "base/log.h"

namespace lipkit {

MatrixDiff CompareMatrices(const MatrixF &a, const MatrixF &b) {
  LK_ASSERT(a.rows() == b.rows() && a.cols() == b.cols());
  MatrixDiff d;
  double diff_sq = 0.0, ref_sq = 0.0;
  for (int32 r = 0; r < a.rows(); r++) {
    for (int32 c = 0; c < a.cols(); c++) {
      double x = a(r, c), y = b(r, c);
      bool xn = std::isnan(x), yn = std::isnan(y);
      if (xn || yn) {
        if (xn != yn) d.nan_mismatch++;
        continue;
      }
      if (x == y) {  // also equal infinities
        if (std::isfinite(x)) ref_sq += x * x;
        continue;
      }
      double diff = std::fabs(x - y);
      double scale = std::max(std::fabs(x), std::fabs(y));
      double rel = scale > 0 ? diff / scale : 0.0;
      if (diff > d.max_abs || std::isinf(diff)) {
        d.max_abs = diff;
        d.worst_row = r;
        d.worst_col = c;
      }
      if (rel > d.max_rel) d.max_rel = rel;
      diff_sq += diff * diff;
      if (std::isfinite(x)) ref_sq += x * x;
    }
  }
  d.rel_norm = ref_sq > 0 ? std::sqrt(diff_sq / ref_sq)
                          : (diff_sq > 0 ? INFINITY : 0.0);
  return d;
}

}  // namespace lipkit
