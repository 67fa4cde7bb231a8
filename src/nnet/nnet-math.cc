// nnet/nnet-math.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "nnet/nnet-math.h"

#include <cblas.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>

#include "base/log.h"
#include "nnet/nnet-parallel.h"

namespace lipkit {

namespace {

// Products below this many multiply-adds (about 20 us) run on one thread.
constexpr int64 kTeamMinMacs = int64(1) << 20;
// Chunks of output columns or rows are multiples of this (whole kernel
// tiles), and at least this big.
constexpr int64 kTeamAlign = 64;

inline void BlasGemm(bool ta, bool tb, int32 m, int32 n, int32 k, float alpha,
                     const float *a, int32 lda, const float *b, int32 ldb,
                     float beta, float *c, int32 ldc) {
  cblas_sgemm(CblasRowMajor, ta ? CblasTrans : CblasNoTrans,
              tb ? CblasTrans : CblasNoTrans, m, n, k, alpha, a, lda, b, ldb,
              beta, c, ldc);
}

inline void BlasGemm(bool ta, bool tb, int32 m, int32 n, int32 k,
                     double alpha, const double *a, int32 lda, const double *b,
                     int32 ldb, double beta, double *c, int32 ldc) {
  cblas_dgemm(CblasRowMajor, ta ? CblasTrans : CblasNoTrans,
              tb ? CblasTrans : CblasNoTrans, m, n, k, alpha, a, lda, b, ldb,
              beta, c, ldc);
}

}  // namespace

template <typename Real>
void Gemm(bool trans_a, bool trans_b, int32 m, int32 n, int32 k, Real alpha,
          const Real *a, int32 lda, const Real *b, int32 ldb, Real beta,
          Real *c, int32 ldc) {
  if (TeamSize() == 1 || static_cast<int64>(m) * n * k < kTeamMinMacs) {
    BlasGemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
    return;
  }
  // One block of C per thread, cut along its longer side, so that the
  // operand every thread reads whole (and packs) is the smaller one.
  if (m <= n) {
    ParallelFor(n, kTeamAlign, kTeamAlign, [&](int64 j0, int64 j1) {
      const Real *bj = trans_b ? b + j0 * ldb : b + j0;
      BlasGemm(trans_a, trans_b, m, static_cast<int32>(j1 - j0), k, alpha, a,
               lda, bj, ldb, beta, c + j0, ldc);
    });
  } else {
    ParallelFor(m, kTeamAlign, kTeamAlign, [&](int64 i0, int64 i1) {
      const Real *ai = trans_a ? a + i0 : a + i0 * lda;
      BlasGemm(trans_a, trans_b, static_cast<int32>(i1 - i0), n, k, alpha, ai,
               lda, b, ldb, beta, c + i0 * ldc, ldc);
    });
  }
}

template void Gemm<float>(bool, bool, int32, int32, int32, float,
                          const float *, int32, const float *, int32, float,
                          float *, int32);
template void Gemm<double>(bool, bool, int32, int32, int32, double,
                           const double *, int32, const double *, int32,
                           double, double *, int32);

template <typename Real>
void AddMatMat(Real alpha, const Matrix<Real> &a, bool trans_a,
               const Matrix<Real> &b, bool trans_b, Real beta,
               Matrix<Real> *c) {
  int32 m = trans_a ? a.cols() : a.rows(), k = trans_a ? a.rows() : a.cols();
  int32 kb = trans_b ? b.cols() : b.rows(), n = trans_b ? b.rows() : b.cols();
  LK_ASSERT(k == kb);
  if (beta == 0) {
    c->resize(m, n);
  } else {
    LK_ASSERT(c->rows() == m && c->cols() == n);
  }
  if (m == 0 || n == 0) return;
  if (k == 0) {
    if (beta == 0) c->setZero(); else *c *= beta;
    return;
  }
  Gemm<Real>(trans_a, trans_b, m, n, k, alpha, a.data(), a.cols(), b.data(),
             b.cols(), beta, c->data(), c->cols());
}

template void AddMatMat<float>(float, const MatrixF &, bool, const MatrixF &,
                               bool, float, MatrixF *);
template void AddMatMat<double>(double, const MatrixD &, bool,
                                const MatrixD &, bool, double, MatrixD *);

void SetBlasThreads(int32 num_threads) {
  if (num_threads < 1) LK_ERR << "Number of threads must be >= 1, got "
                              << num_threads;
  // OpenBLAS stays single-threaded; the products are split over the team.
  openblas_set_num_threads(1);
  SetTeamSize(num_threads);
}

int32 GetBlasThreads() { return TeamSize(); }

std::string DescribeBlas() {
  const char *core = openblas_get_corename();
  return std::string("OpenBLAS ") + (core ? core : "?") + ", " +
         std::to_string(GetBlasThreads()) + " thread(s)";
}

void PreferFastBlasKernels(char **argv) {
  // Opt-in only: the machine's administrator may have pinned the kernels
  // because others compute wrong results on this CPU.
  if (!std::getenv("LIPKIT_FAST_BLAS") || std::getenv("OPENBLAS_CORETYPE"))
    return;
  __builtin_cpu_init();
  if (!(__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
        __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl") &&
        __builtin_cpu_supports("avx512cd")))
    return;
  const char *core = openblas_get_corename();
  if (!core || (std::strcmp(core, "Haswell") != 0 && std::strcmp(core, "Zen") != 0))
    return;
  setenv("OPENBLAS_CORETYPE", "SkylakeX", 1);
  execv("/proc/self/exe", argv);
  // exec failed (no /proc?): carry on with the kernels already loaded.
  unsetenv("OPENBLAS_CORETYPE");
}

double GaussRandom::Uniform() {
  // 53 random bits from two 32-bit draws; mt19937 output is fully specified.
  uint64 hi = gen_() >> 5, lo = gen_() >> 6;
  return (hi * 67108864.0 + lo) * (1.0 / 9007199254740992.0);
}

double GaussRandom::Next() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  double u1;
  do {
    u1 = Uniform();
  } while (u1 <= 0.0);
  double u2 = Uniform();
  double r = std::sqrt(-2.0 * std::log(u1)), theta = 2.0 * M_PI * u2;
  spare_ = r * std::sin(theta);
  have_spare_ = true;
  return r * std::cos(theta);
}

}  // namespace lipkit
