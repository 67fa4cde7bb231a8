// matrix/matrix-common.h -- the matrix and vector types used everywhere.
//
// Only <Eigen/Core> is included here; headers that need decompositions
// (<Eigen/Dense>, <Eigen/Cholesky>, ...) include them in their .cc files so
// the heavy templates stay out of widely included headers.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_MATRIX_MATRIX_COMMON_H_
#define LIPKIT_MATRIX_MATRIX_COMMON_H_

#include <Eigen/Core>

#include "base/types.h"

namespace lipkit {

/// Dense matrix, row-major (one row per frame, as Kaldi stores it), so a
/// row is contiguous and binary I/O is a single block copy.
template <typename Real>
using Matrix =
    Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Dense column vector.
template <typename Real>
using Vector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;

typedef Matrix<float> MatrixF;
typedef Matrix<double> MatrixD;
typedef Vector<float> VectorF;
typedef Vector<double> VectorD;

}  // namespace lipkit

#endif  // LIPKIT_MATRIX_MATRIX_COMMON_H_
