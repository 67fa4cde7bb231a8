// matrix/blas-glue.h -- large matrix products through BLAS (OpenBLAS).
//
// Eigen's own product is fine for small matrices; network layers and
// batched likelihoods (thousands of frames times hundreds of dimensions)
// go through sgemm/dgemm here.  <cblas.h> stays in the .cc file.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_MATRIX_BLAS_GLUE_H_
#define LIPKIT_MATRIX_BLAS_GLUE_H_

#include "matrix/matrix-common.h"

namespace lipkit {

/// Whether an operand is used as is or transposed.
enum MatrixTransposeType { kNoTrans = 0, kTrans = 1 };

/// A read-only row-major operand: a whole matrix or any block of one (rows
/// contiguous, any row stride), e.g. m.middleRows(t, n).
typedef Eigen::Ref<const MatrixF, 0, Eigen::OuterStride<>> ConstMatrixRefF;
typedef Eigen::Ref<const MatrixD, 0, Eigen::OuterStride<>> ConstMatrixRefD;

/// C = alpha * op(A) * op(B) + beta * C, with op(X) = X or X^T (cblas_sgemm).
/// If beta == 0, *c is resized to rows(op(A)) x cols(op(B)) and its old
/// contents are ignored (NaNs included); otherwise *c must already have that
/// size.  Throws lipkit::Error if the inner dimensions do not agree.
/// c must not alias a or b.
void Gemm(float alpha, const ConstMatrixRefF &a, MatrixTransposeType trans_a,
          const ConstMatrixRefF &b, MatrixTransposeType trans_b, float beta,
          MatrixF *c);
/// The same in double precision (cblas_dgemm).
void Gemm(double alpha, const ConstMatrixRefD &a, MatrixTransposeType trans_a,
          const ConstMatrixRefD &b, MatrixTransposeType trans_b, double beta,
          MatrixD *c);

}  // namespace lipkit

#endif  // LIPKIT_MATRIX_BLAS_GLUE_H_
