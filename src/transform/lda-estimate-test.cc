// transform/lda-estimate-test.cc -- LDA on data drawn from known classes.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include "transform/lda-estimate.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "base/log.h"

namespace lipkit {
namespace {

// n frames of N(mean, chol chol^T).
MatrixF Draw(const VectorD &mean, const MatrixD &chol, int32 n,
             std::mt19937 *rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  MatrixF x(n, mean.size());
  for (int32 t = 0; t < n; ++t) {
    VectorD z(mean.size());
    for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = g(*rng);
    x.row(t) = (mean + chol * z).cast<float>().transpose();
  }
  return x;
}

MatrixD RandomMatrix(int32 r, int32 c, std::mt19937 *rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  MatrixD m(r, c);
  for (int32 i = 0; i < r; ++i)
    for (int32 j = 0; j < c; ++j) m(i, j) = g(*rng);
  return m;
}

TEST(LdaEstimate, WithinClassUnitAndBetweenClassDiagonal) {
  std::mt19937 rng(7);
  const int32 dim = 6, num_classes = 5, n = 3000;
  const MatrixD chol = RandomMatrix(dim, dim, &rng) * 0.5 +
                       MatrixD::Identity(dim, dim);
  LdaAccs accs(num_classes, dim);
  std::vector<MatrixF> data;
  for (int32 c = 0; c < num_classes; ++c) {
    data.push_back(Draw(RandomMatrix(dim, 1, &rng).col(0) * 2.0, chol, n, &rng));
    accs.Accumulate(data.back(), c, nullptr);
  }
  // The covariances computed here from the frames themselves, not from the
  // statistics.
  double total = 0;
  VectorD mean = VectorD::Zero(dim);
  for (const MatrixF &x : data) {
    mean += x.cast<double>().colwise().sum().transpose();
    total += x.rows();
  }
  mean /= total;
  MatrixD within = MatrixD::Zero(dim, dim), between = MatrixD::Zero(dim, dim);
  for (const MatrixF &x : data) {
    const VectorD mc = x.cast<double>().colwise().mean().transpose();
    const MatrixD d = x.cast<double>().rowwise() - mc.transpose();
    within += d.transpose() * d;
    between += x.rows() * (mc - mean) * (mc - mean).transpose();
  }
  within /= total;
  between /= total;

  LdaEstimateOptions opts;
  opts.dim = 4;
  MatrixF m, full;
  VectorD eig;
  accs.Estimate(opts, &m, &full, &eig);
  ASSERT_EQ(m.rows(), 4);
  ASSERT_EQ(m.cols(), dim);
  ASSERT_EQ(full.rows(), dim);
  const MatrixD f = full.cast<double>();
  const MatrixD w_t = f * within * f.transpose();
  const MatrixD b_t = f * between * f.transpose();
  // Tolerance 1e-4 relative (the matrices are stored in float).
  EXPECT_LT((w_t - MatrixD::Identity(dim, dim)).cwiseAbs().maxCoeff(), 1e-4);
  const double scale = b_t.diagonal().cwiseAbs().maxCoeff();
  for (int32 i = 0; i < dim; ++i) {
    EXPECT_NEAR(b_t(i, i), eig(i), 1e-4 * scale);
    for (int32 j = 0; j < dim; ++j)
      if (i != j) {
        EXPECT_LT(std::abs(b_t(i, j)), 1e-4 * scale);
      }
    if (i > 0) {
      EXPECT_GE(eig(i - 1), eig(i));
    }
  }
  // Rank C - 1: the last direction carries no between-class variance.
  EXPECT_LT(eig(dim - 1), 1e-6 * eig(0));
  EXPECT_TRUE(m.isApprox(full.topRows(4)));
}

TEST(LdaEstimate, FirstDirectionSeparatesTwoClasses) {
  std::mt19937 rng(3);
  const int32 dim = 5, n = 20000;
  // Shared within-class covariance Sigma = L L^T; the classes differ along
  // delta, so the Fisher direction is Sigma^{-1} delta.
  MatrixD chol = MatrixD::Identity(dim, dim);
  chol(1, 0) = 0.8;
  chol(2, 2) = 2.0;
  chol(4, 3) = -0.5;
  VectorD delta = VectorD::Zero(dim);
  delta(0) = 1.0;
  delta(2) = 2.0;
  delta(3) = -1.0;
  LdaAccs accs(2, dim);
  accs.Accumulate(Draw(VectorD::Zero(dim), chol, n, &rng), 0, nullptr);
  accs.Accumulate(Draw(delta, chol, n, &rng), 1, nullptr);
  LdaEstimateOptions opts;
  opts.dim = 1;
  MatrixF m;
  accs.Estimate(opts, &m, nullptr, nullptr);
  const VectorD fisher = (chol * chol.transpose()).llt().solve(delta);
  const VectorD row = m.row(0).cast<double>().transpose();
  const double cosine = std::abs(row.dot(fisher)) / (row.norm() * fisher.norm());
  EXPECT_GT(cosine, 0.999);  // within 2.6 degrees of the known direction
  // Projected class means differ by several within-class deviations (the
  // projection has unit within-class variance).
  EXPECT_GT(std::abs(row.dot(delta)), 1.0);
}

TEST(LdaEstimate, RemoveOffsetCentresTheOutput) {
  std::mt19937 rng(5);
  const int32 dim = 3;
  LdaAccs accs(3, dim);
  std::vector<MatrixF> data;
  for (int32 c = 0; c < 3; ++c) {
    VectorD mean = VectorD::Constant(dim, 5.0);
    mean(c) += 3.0;
    data.push_back(Draw(mean, MatrixD::Identity(dim, dim), 500, &rng));
    accs.Accumulate(data.back(), c, nullptr);
  }
  LdaEstimateOptions opts;
  opts.dim = 2;
  opts.remove_offset = true;
  MatrixF m;
  accs.Estimate(opts, &m, nullptr, nullptr);
  ASSERT_EQ(m.cols(), dim + 1);
  VectorD sum = VectorD::Zero(2);
  double n = 0;
  for (const MatrixF &x : data)
    for (Eigen::Index t = 0; t < x.rows(); ++t, ++n)
      sum += (m.leftCols(dim) * x.row(t).transpose() + m.col(dim))
                 .cast<double>();
  EXPECT_LT((sum / n).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(LdaEstimate, WeightsCountAsRepeatedFrames) {
  std::mt19937 rng(9);
  MatrixF x = Draw(VectorD::Zero(2), MatrixD::Identity(2, 2), 10, &rng);
  LdaAccs a(2, 2), b(2, 2);
  VectorF w = VectorF::Constant(10, 2.0f);
  a.Accumulate(x, 1, &w);
  b.Accumulate(x, 1, nullptr);
  b.Accumulate(x, 1, nullptr);
  std::ostringstream sa, sb;
  a.Write(sa, false);
  b.Write(sb, false);
  EXPECT_EQ(sa.str(), sb.str());
}

TEST(LdaEstimate, ReadAddsAndRejectsBadInput) {
  std::mt19937 rng(11);
  LdaAccs accs(3, 2);
  for (int32 c = 0; c < 3; ++c)
    accs.Accumulate(Draw(VectorD::Constant(2, c), MatrixD::Identity(2, 2),
                         50, &rng), c, nullptr);
  for (bool binary : {true, false}) {
    std::ostringstream os;
    accs.Write(os, binary);
    LdaAccs twice;
    std::istringstream is1(os.str()), is2(os.str());
    twice.Read(is1, binary, true);
    twice.Read(is2, binary, true);
    EXPECT_NEAR(twice.TotalCount(), 2 * accs.TotalCount(), 1e-9);
    LdaEstimateOptions opts;
    opts.dim = 2;
    MatrixF m1, m2;
    accs.Estimate(opts, &m1, nullptr, nullptr);
    twice.Estimate(opts, &m2, nullptr, nullptr);
    // Doubling every statistic leaves the covariances, hence LDA, the same
    // (up to the sign of each row).
    for (int32 i = 0; i < 2; ++i)
      EXPECT_NEAR(std::abs(m1.row(i).dot(m2.row(i))), m1.row(i).squaredNorm(),
                  1e-4 * m1.row(i).squaredNorm());
    // Truncated input throws.
    std::istringstream cut(os.str().substr(0, os.str().size() / 2));
    LdaAccs bad;
    EXPECT_THROW(bad.Read(cut, binary, false), Error);
  }
  // Different sizes cannot be summed.
  std::ostringstream os;
  LdaAccs(4, 2).Write(os, true);
  std::istringstream is(os.str());
  EXPECT_THROW(accs.Read(is, true, true), Error);
}

TEST(LdaEstimate, RejectsTooLargeDimension) {
  LdaAccs accs(3, 4);
  std::mt19937 rng(1);
  for (int32 c = 0; c < 3; ++c)
    accs.Accumulate(Draw(VectorD::Constant(4, c), MatrixD::Identity(4, 4), 20,
                         &rng), c, nullptr);
  LdaEstimateOptions opts;
  opts.dim = 3;  // 3 classes: the between-class covariance has rank 2
  MatrixF m;
  EXPECT_THROW(accs.Estimate(opts, &m, nullptr, nullptr), Error);
  opts.allow_large_dim = true;
  accs.Estimate(opts, &m, nullptr, nullptr);
  EXPECT_EQ(m.rows(), 3);
  opts.dim = 5;
  EXPECT_THROW(accs.Estimate(opts, &m, nullptr, nullptr), Error);
  LdaAccs empty(3, 4);
  opts.dim = 2;
  EXPECT_THROW(empty.Estimate(opts, &m, nullptr, nullptr), Error);
}

}  // namespace
}  // namespace lipkit
