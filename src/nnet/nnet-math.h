// nnet/nnet-math.h -- the dense kernels the network components use: matrix
// products through BLAS (sgemm/dgemm), the thread count of BLAS, and a
// portable seeded Gaussian generator for initialisation.
//
// <cblas.h> is included only in nnet-math.cc so that OpenBLAS's macros stay
// out of every file that includes a network header.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_MATH_H_
#define LIPKIT_NNET_NNET_MATH_H_

#include <random>
#include <string>

#include "base/types.h"
#include "matrix/matrix-common.h"

namespace lipkit {

/// C = alpha * op(A) * op(B) + beta * C on row-major raw storage, where
/// op(A) is M x K, op(B) is K x N and C is M x N; lda/ldb/ldc are row
/// strides.  With beta == 0, C need not be initialised.  float -> sgemm,
/// double -> dgemm; products of 2^20 multiply-adds or more are split into
/// one block of C per team thread.
template <typename Real>
void Gemm(bool trans_a, bool trans_b, int32 m, int32 n, int32 k, Real alpha,
          const Real *a, int32 lda, const Real *b, int32 ldb, Real beta,
          Real *c, int32 ldc);

/// (*c) = alpha * op(a) * op(b) + beta * (*c) for whole matrices.  When
/// beta == 0, *c is resized (no allocation if it already has the size);
/// otherwise its size must match.
template <typename Real>
void AddMatMat(Real alpha, const Matrix<Real> &a, bool trans_a,
               const Matrix<Real> &b, bool trans_b, Real beta,
               Matrix<Real> *c);

/// Sets the number of threads the network's arithmetic uses (>= 1): OpenBLAS
/// is made single-threaded and Gemm() and the element-wise passes are split
/// over a team of num_threads threads (nnet-parallel.h).  Until this is
/// called, Gemm() is one OpenBLAS call with OpenBLAS's own threading.
void SetBlasThreads(int32 num_threads);
/// The number of threads set by SetBlasThreads (1 before).
int32 GetBlasThreads();
/// "OpenBLAS <kernel core>, <n> thread(s)", for log lines.
std::string DescribeBlas();

/// OpenBLAS 0.3.21 (Debian 12) does not recognise AMD Zen 4 and falls back
/// to its AVX2 ("Haswell"/"Zen") kernels, which reach half the SGEMM rate of
/// its AVX-512 ("SkylakeX") kernels on the same chip.  The kernel set is
/// chosen when the library loads, from OPENBLAS_CORETYPE, so this function,
/// called first thing in main(), re-executes the program with
/// OPENBLAS_CORETYPE=SkylakeX when LIPKIT_FAST_BLAS=1 is set (opt-in), the
/// CPU has AVX-512 (F, BW, DQ, VL, CD), OpenBLAS picked an AVX2 core and
/// OPENBLAS_CORETYPE is not set.  Otherwise (or if exec fails) it returns.
void PreferFastBlasKernels(char **argv);

/// Standard-normal numbers from a seeded mt19937 by the Box-Muller
/// transform, so that a seed gives the same model with any C++ library
/// (std::normal_distribution is implementation-defined).
class GaussRandom {
 public:
  explicit GaussRandom(uint32 seed) : gen_(seed) {}
  double Next();
  /// Uniform in [0, 1).
  double Uniform();
  std::mt19937 &generator() { return gen_; }

 private:
  std::mt19937 gen_;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_MATH_H_
