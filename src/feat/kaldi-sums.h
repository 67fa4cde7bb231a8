// feat/kaldi-sums.h -- dot products and a matrix-vector product that add
// in the same order as the BLAS Kaldi's reference features were made with
// (OpenBLAS, x86-64 Haswell kernels, float), so that sums round as Kaldi's.
//
// Float rounding of these sums moves high-order MFCCs by up to 1e-4 once
// liftered (a lifter of 22 multiplies c11 by 12); reproducing the order
// keeps lipkit's MFCCs within 1e-4 of Kaldi's.  The orders were checked
// against Kaldi's own output (its cepstra of digital silence, where every
// rounding shows, are reproduced exactly).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FEAT_KALDI_SUMS_H_
#define LIPKIT_FEAT_KALDI_SUMS_H_

#include "base/types.h"

namespace lipkit {

/// sum_i x[i] y[i]: blocks of 32 in eight-lane fused multiply-adds, the
/// rest as float products added in double (as OpenBLAS's sdot).
float KaldiDot(const float *x, const float *y, int32 n);

/// sum_i x[i]: pairs added in float, the pairs added in double (OpenBLAS's
/// sdot with a zero stride, which Kaldi's Vector::Sum uses).
float KaldiSum(const float *x, int32 n);

/// y = A x for a row-major rows x cols matrix A (as Kaldi's AddMatVec
/// through OpenBLAS's sgemv, transposed kernel).
void KaldiMatVec(const float *a, int32 rows, int32 cols, const float *x,
                 float *y);

}  // namespace lipkit

#endif  // LIPKIT_FEAT_KALDI_SUMS_H_
