// bsc/nnls-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/nnls.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/QR>

#include "base/log.h"

namespace lipkit {
namespace {

MatrixD RandomMatrix(int m, int n, std::mt19937 *rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  MatrixD a(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = g(*rng);
  return a;
}

VectorD RandomVector(int m, std::mt19937 *rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  VectorD v(m);
  for (int i = 0; i < m; ++i) v(i) = g(*rng);
  return v;
}

// The global minimum of ||A x - b||^2 over x >= 0 by brute force: for every
// subset S of the columns, the unconstrained least-squares solution on S (0
// elsewhere); of those that are feasible (x_S >= 0), the one with the least
// objective.  The optimum's support is one of the subsets, so this is exact
// up to rounding.
double ExhaustiveNnls(const MatrixD &A, const VectorD &b, VectorD *best_x) {
  const int n = static_cast<int>(A.cols());
  double best = (b).squaredNorm();
  best_x->setZero(n);
  for (int mask = 1; mask < (1 << n); ++mask) {
    std::vector<int> cols;
    for (int j = 0; j < n; ++j)
      if (mask & (1 << j)) cols.push_back(j);
    Eigen::MatrixXd as(A.rows(), static_cast<Eigen::Index>(cols.size()));
    for (size_t k = 0; k < cols.size(); ++k) as.col(k) = A.col(cols[k]);
    Eigen::VectorXd xs = as.colPivHouseholderQr().solve(b);
    if (xs.minCoeff() < -1e-12) continue;
    VectorD x = VectorD::Zero(n);
    for (size_t k = 0; k < cols.size(); ++k) x(cols[k]) = std::max(0.0, xs(k));
    double obj = (A * x - b).squaredNorm();
    if (obj < best) {
      best = obj;
      *best_x = x;
    }
  }
  return best;
}

// KKT conditions of the NNLS problem at x, with tolerance tol on the
// gradient w = A^T (b - A x).
void ExpectKkt(const MatrixD &A, const VectorD &b, const VectorD &x,
               double tol) {
  VectorD w = A.transpose() * (b - A * x);
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    EXPECT_GE(x(j), 0.0) << "j=" << j;
    if (x(j) > 0)
      EXPECT_NEAR(w(j), 0.0, tol) << "j=" << j << " (passive)";
    else
      EXPECT_LE(w(j), tol) << "j=" << j << " (active)";
  }
}

// MATLAB's lsqnonneg documentation example, whose solution is [0; 0.6929].
TEST(Nnls, MatlabDocumentationExample) {
  MatrixD C(4, 2);
  C << 0.0372, 0.2869, 0.6861, 0.7071, 0.6233, 0.6245, 0.6344, 0.6170;
  VectorD d(4);
  d << 0.8587, 0.1781, 0.0747, 0.8405;
  VectorD x;
  NnlsResult r = Nnls(C, d, &x);
  EXPECT_TRUE(r.converged);
  ASSERT_EQ(x.size(), 2);
  EXPECT_EQ(x(0), 0.0);
  EXPECT_NEAR(x(1), 0.6929, 5e-5);  // the documentation prints 4 decimals
  // And exactly the least-squares fit on column 1 alone.
  EXPECT_NEAR(x(1), C.col(1).dot(d) / C.col(1).squaredNorm(), 1e-12);
  EXPECT_NEAR(r.residual_norm, (C * x - d).norm(), 1e-12);
}

TEST(Nnls, HandSolvedCases) {
  VectorD x;
  // Identity: the positive part of b.
  MatrixD I = MatrixD::Identity(3, 3);
  VectorD b(3);
  b << 1.0, -1.0, 0.5;
  Nnls(I, b, &x);
  EXPECT_NEAR(x(0), 1.0, 1e-15);
  EXPECT_EQ(x(1), 0.0);
  EXPECT_NEAR(x(2), 0.5, 1e-15);
  // b = 0 gives x = 0 with no step.
  NnlsResult r = Nnls(I, VectorD::Zero(3), &x);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(x, VectorD::Zero(3));
  // A zero column stays at 0; the other takes the fit.
  MatrixD A(2, 2);
  A << 0.0, 1.0, 0.0, 1.0;
  VectorD b2(2);
  b2 << 2.0, 4.0;
  Nnls(A, b2, &x);
  EXPECT_EQ(x(0), 0.0);
  EXPECT_NEAR(x(1), 3.0, 1e-14);
  // Two identical columns: the fit is shared out somehow, but the
  // objective is the least-squares one.
  MatrixD D(2, 2);
  D << 1.0, 1.0, 2.0, 2.0;
  VectorD b3(2);
  b3 << 1.0, 2.0;
  r = Nnls(D, b3, &x);
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(x.sum(), 1.0, 1e-12);
  EXPECT_NEAR(r.residual_norm, 0.0, 1e-12);
  // A step that hits the boundary: the unconstrained solution of columns
  // 0 and 1 is (2, -1); NNLS keeps column 0 alone.
  MatrixD B(2, 2);
  B << 1.0, 1.0, 0.0, 1.0;
  VectorD b4(2);
  b4 << 1.0, -1.0;
  Nnls(B, b4, &x);
  EXPECT_NEAR(x(0), 1.0, 1e-14);
  EXPECT_EQ(x(1), 0.0);
}

TEST(Nnls, PositiveUnconstrainedSolutionIsTheLeastSquaresOne) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    MatrixD A = RandomMatrix(12, 5, &rng);
    VectorD x0(5);
    for (int j = 0; j < 5; ++j) x0(j) = 0.5 + std::fabs(RandomVector(1, &rng)(0));
    VectorD b = A * x0 + 0.01 * RandomVector(12, &rng);
    Eigen::VectorXd ls = A.colPivHouseholderQr().solve(b);
    ASSERT_GT(ls.minCoeff(), 0.0);
    VectorD x;
    NnlsResult r = Nnls(A, b, &x);
    EXPECT_TRUE(r.converged);
    EXPECT_LT((x - ls).cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
  }
}

// Against the exhaustive active-set search on small random problems:
// tall (unique solution: x within 1e-8), square, and wide (rank deficient,
// so only the objective is unique: within 1e-10 relative).
TEST(Nnls, MatchesExhaustiveActiveSetSearch) {
  std::mt19937 rng(20260101);
  int num_nonzero_active = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 6;
    const int m = (trial % 3 == 0) ? n + 4 : (trial % 3 == 1) ? n : std::max(1, n - 2);
    MatrixD A = RandomMatrix(m, n, &rng);
    VectorD b = RandomVector(m, &rng);
    if (trial % 5 == 0) A = A.cwiseAbs();  // non-negative poses, as visemes
    VectorD x, xe;
    NnlsResult r = Nnls(A, b, &x);
    double obj = (A * x - b).squaredNorm();
    double best = ExhaustiveNnls(A, b, &xe);
    EXPECT_TRUE(r.converged) << "trial " << trial;
    EXPECT_NEAR(obj, best, 1e-10 * std::max(1.0, best)) << "trial " << trial;
    if (m >= n + 4) {
      EXPECT_LT((x - xe).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
    }
    ExpectKkt(A, b, x, 1e-9);
    for (int j = 0; j < n; ++j) num_nonzero_active += (x(j) == 0 && xe(j) == 0);
  }
  // The random problems do exercise the constraints.
  EXPECT_GT(num_nonzero_active, 100);
}

TEST(Nnls, LargerProblemsMeetKkt) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 40; ++trial) {
    MatrixD A = RandomMatrix(30, 15, &rng).cwiseAbs();
    VectorD b = RandomVector(30, &rng);
    VectorD x;
    NnlsResult r = Nnls(A, b, &x);
    EXPECT_TRUE(r.converged);
    EXPECT_LE(r.iterations, 45);
    ExpectKkt(A, b, x, 1e-9);
  }
}

TEST(Nnls, EmptyProblems) {
  VectorD x;
  NnlsResult r = Nnls(MatrixD(3, 0), VectorD::Ones(3), &x);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(x.size(), 0);
  EXPECT_NEAR(r.residual_norm, std::sqrt(3.0), 1e-15);
  r = Nnls(MatrixD(0, 2), VectorD(0), &x);
  EXPECT_EQ(x, VectorD::Zero(2));
}

TEST(Nnls, BadInputsThrow) {
  VectorD x;
  EXPECT_THROW(Nnls(MatrixD::Identity(3, 3), VectorD::Ones(2), &x), Error);
  VectorD b = VectorD::Ones(3);
  b(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Nnls(MatrixD::Identity(3, 3), b, &x), Error);
  MatrixD A = MatrixD::Identity(3, 3);
  A(0, 2) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Nnls(A, VectorD::Ones(3), &x), Error);
}

TEST(Nnls, IterationLimitReturnsAFeasibleIterate) {
  std::mt19937 rng(11);
  MatrixD A = RandomMatrix(20, 10, &rng).cwiseAbs();
  VectorD b = RandomVector(20, &rng).cwiseAbs();
  NnlsOptions opts;
  opts.max_iterations = 1;
  VectorD x;
  NnlsResult r = Nnls(A, b, &x, opts);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_GE(x.minCoeff(), 0.0);
  // One step from x = 0 cannot meet the KKT conditions of this problem.
  NnlsResult full = Nnls(A, b, &x);
  ASSERT_TRUE(full.converged);
  if (full.iterations > 1) {
    EXPECT_FALSE(r.converged);
  }
}

}  // namespace
}  // namespace lipkit
