// matrix/blas-glue.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "matrix/blas-glue.h"

#include <cblas.h>

#include <algorithm>

#include "base/log.h"

namespace lipkit {

namespace {

template <typename Real, typename Ref>
bool PrepareGemm(const Ref &a, MatrixTransposeType trans_a, const Ref &b,
                 MatrixTransposeType trans_b, Real beta, Matrix<Real> *c,
                 int *m, int *n, int *k) {
  const Eigen::Index ar = trans_a == kNoTrans ? a.rows() : a.cols();
  const Eigen::Index ac = trans_a == kNoTrans ? a.cols() : a.rows();
  const Eigen::Index br = trans_b == kNoTrans ? b.rows() : b.cols();
  const Eigen::Index bc = trans_b == kNoTrans ? b.cols() : b.rows();
  if (ac != br)
    LK_ERR << "Gemm: op(A) is " << ar << " x " << ac << " but op(B) is "
           << br << " x " << bc;
  LK_ASSERT(c->data() == nullptr ||
            (c->data() != a.data() && c->data() != b.data()));
  if (beta == Real(0)) {
    c->resize(ar, bc);
  } else if (c->rows() != ar || c->cols() != bc) {
    LK_ERR << "Gemm: C is " << c->rows() << " x " << c->cols()
           << ", expected " << ar << " x " << bc << " (beta != 0)";
  }
  *m = static_cast<int>(ar);
  *n = static_cast<int>(bc);
  *k = static_cast<int>(ac);
  if (ar == 0 || bc == 0) return false;
  if (ac == 0) {  // BLAS wants lda >= 1; the product is empty anyway.
    if (beta == Real(0))
      c->setZero();
    else
      *c *= beta;
    return false;
  }
  return true;
}

// Leading dimension of a row-major operand (at least 1, as BLAS requires).
template <typename Ref>
int Ld(const Ref &x) {
  return static_cast<int>(std::max<Eigen::Index>(x.outerStride(), 1));
}

CBLAS_TRANSPOSE Op(MatrixTransposeType t) {
  return t == kNoTrans ? CblasNoTrans : CblasTrans;
}

}  // namespace

void Gemm(float alpha, const ConstMatrixRefF &a, MatrixTransposeType trans_a,
          const ConstMatrixRefF &b, MatrixTransposeType trans_b, float beta,
          MatrixF *c) {
  int m, n, k;
  if (!PrepareGemm(a, trans_a, b, trans_b, beta, c, &m, &n, &k)) return;
  cblas_sgemm(CblasRowMajor, Op(trans_a), Op(trans_b), m, n, k, alpha,
              a.data(), Ld(a), b.data(), Ld(b), beta, c->data(),
              static_cast<int>(c->cols()));
}

void Gemm(double alpha, const ConstMatrixRefD &a, MatrixTransposeType trans_a,
          const ConstMatrixRefD &b, MatrixTransposeType trans_b, double beta,
          MatrixD *c) {
  int m, n, k;
  if (!PrepareGemm(a, trans_a, b, trans_b, beta, c, &m, &n, &k)) return;
  cblas_dgemm(CblasRowMajor, Op(trans_a), Op(trans_b), m, n, k, alpha,
              a.data(), Ld(a), b.data(), Ld(b), beta, c->data(),
              static_cast<int>(c->cols()));
}

}  // namespace lipkit
