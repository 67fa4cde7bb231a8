// matrix/blas-glue-test.cc -- Gemm against Eigen's own product.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 reports false -W(maybe-)uninitialized warnings inside Eigen's AVX-512 product
// kernels (used here for the reference products).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

#include "matrix/blas-glue.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "base/log.h"

namespace lipkit {
namespace {

template <typename Real>
Matrix<Real> Random(std::mt19937 *rng, int rows, int cols) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix<Real> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i)
    m.data()[i] = static_cast<Real>(u(*rng));
  return m;
}

// max |x - y| / max |y|: relative to the size of the reference.
template <typename Real>
double RelErr(const Matrix<Real> &x, const Matrix<Real> &y) {
  double num = 0, den = 0;
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    num = std::max(num, std::abs(double(x.data()[i]) - double(y.data()[i])));
    den = std::max(den, std::abs(double(y.data()[i])));
  }
  return den == 0 ? num : num / den;
}

template <typename Real>
void CheckAgainstEigen() {
  std::mt19937 rng(11);
  const int sizes[][3] = {{1, 1, 1}, {7, 5, 3}, {64, 128, 96}, {300, 40, 513},
                          {2, 1000, 3}};
  for (const auto &s : sizes) {
    const int m = s[0], k = s[1], n = s[2];
    for (int ta = 0; ta < 2; ++ta) {
      for (int tb = 0; tb < 2; ++tb) {
        Matrix<Real> a = ta ? Random<Real>(&rng, k, m) : Random<Real>(&rng, m, k);
        Matrix<Real> b = tb ? Random<Real>(&rng, n, k) : Random<Real>(&rng, k, n);
        Matrix<Real> c0 = Random<Real>(&rng, m, n);
        Matrix<Real> opa = ta ? Matrix<Real>(a.transpose()) : a;
        Matrix<Real> opb = tb ? Matrix<Real>(b.transpose()) : b;
        Matrix<Real> want = Real(0.5) * opa * opb - Real(2) * c0;
        Matrix<Real> c = c0;
        Gemm(Real(0.5), a, ta ? kTrans : kNoTrans, b, tb ? kTrans : kNoTrans,
             Real(-2), &c);
        EXPECT_LT(RelErr(c, want), 1e-4) << m << "x" << k << "x" << n;
        // beta = 0 resizes and ignores old contents, NaNs included.
        Matrix<Real> d = Matrix<Real>::Constant(1, 1, NAN);
        Gemm(Real(1), a, ta ? kTrans : kNoTrans, b, tb ? kTrans : kNoTrans,
             Real(0), &d);
        Matrix<Real> want0 = opa * opb;
        EXPECT_LT(RelErr(d, want0), 1e-4);
      }
    }
  }
}

TEST(Gemm, FloatMatchesEigen) { CheckAgainstEigen<float>(); }
TEST(Gemm, DoubleMatchesEigen) { CheckAgainstEigen<double>(); }

TEST(Gemm, BlocksWithRowStride) {
  std::mt19937 rng(3);
  MatrixF big = Random<float>(&rng, 50, 30);
  MatrixF w = Random<float>(&rng, 20, 10);
  MatrixF c;
  // Rows 5..24, columns 3..12 of big: row stride 30.
  Gemm(1.0f, big.block(5, 3, 20, 10), kNoTrans, w, kTrans, 0.0f, &c);
  MatrixF want = big.block(5, 3, 20, 10) * w.transpose();
  EXPECT_LT(RelErr(c, want), 1e-4);
}

TEST(Gemm, EmptyAndMismatch) {
  MatrixF a(3, 0), b(0, 4), c;
  Gemm(1.0f, a, kNoTrans, b, kNoTrans, 0.0f, &c);
  EXPECT_EQ(c.rows(), 3);
  EXPECT_EQ(c.cols(), 4);
  EXPECT_EQ(c.cwiseAbs().sum(), 0.0f);
  MatrixF x(3, 4), y(5, 2), z;
  x.setOnes();
  y.setOnes();
  EXPECT_THROW(Gemm(1.0f, x, kNoTrans, y, kNoTrans, 0.0f, &z), Error);
  MatrixF wrong(2, 2);
  EXPECT_THROW(Gemm(1.0f, x, kTrans, x, kNoTrans, 1.0f, &wrong), Error);
}

}  // namespace
}  // namespace lipkit
