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

namespace lipkit {

template <>
void Gemm<float>(bool trans_a, bool trans_b, int32 m, int32 n, int32 k,
                 float alpha, const float *a, int32 lda, const float *b,
                 int32 ldb, float beta, float *c, int32 ldc) {
  cblas_sgemm(CblasRowMajor, trans_a ? CblasTrans : CblasNoTrans,
              trans_b ? CblasTrans : CblasNoTrans, m, n, k, alpha, a, lda, b,
              ldb, beta, c, ldc);
}

template <>
void Gemm<double>(bool trans_a, bool trans_b, int32 m, int32 n, int32 k,
                  double alpha, const double *a, int32 lda, const double *b,
                  int32 ldb, double beta, double *c, int32 ldc) {
  cblas_dgemm(CblasRowMajor, trans_a ? CblasTrans : CblasNoTrans,
              trans_b ? CblasTrans : CblasNoTrans, m, n, k, alpha, a, lda, b,
              ldb, beta, c, ldc);
}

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
  openblas_set_num_threads(num_threads);
}

int32 GetBlasThreads() { return openblas_get_num_threads(); }

std::string DescribeBlas() {
  const char *core = openblas_get_corename();
  return std::string("OpenBLAS ") + (core ? core : "?") + ", " +
         std::to_string(GetBlasThreads()) + " thread(s)";
}

void PreferFastBlasKernels(char **argv) {
  if (std::getenv("OPENBLAS_CORETYPE") || std::getenv("LIPKIT_NO_BLAS_REEXEC"))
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
