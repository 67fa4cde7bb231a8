// transform/fmllr-diag-gmm-test.cc -- fMLLR on features drawn from a GMM and
// distorted by a known affine map.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include "transform/fmllr-diag-gmm.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>
#include <vector>

#include "base/log.h"
#include "transform/transform-common.h"

namespace lipkit {
namespace {

struct DistortedData {
  DiagGmm gmm;
  MatrixF x;         // frames drawn from gmm
  MatrixF x_dist;    // A x + b
  MatrixF one_hot;   // the component that drew each frame
  MatrixD a;         // distortion
  VectorD b;
};

DistortedData MakeDistortedData(int32 dim, int32 num_gauss, int32 n, uint32 seed) {
  DistortedData s;
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.3, 2.0);
  MatrixD means(num_gauss, dim), vars(num_gauss, dim);
  for (int32 m = 0; m < num_gauss; ++m)
    for (int32 i = 0; i < dim; ++i) {
      means(m, i) = 4.0 * g(rng);
      vars(m, i) = u(rng);
    }
  s.gmm.Resize(num_gauss, dim);
  s.gmm.SetParams(VectorD::Constant(num_gauss, 1.0 / num_gauss), means, vars);
  s.a = MatrixD::Identity(dim, dim);
  for (int32 i = 0; i < dim; ++i)
    for (int32 j = 0; j < dim; ++j) s.a(i, j) += 0.25 * g(rng);
  s.b = VectorD(dim);
  for (int32 i = 0; i < dim; ++i) s.b(i) = g(rng);
  s.x.resize(n, dim);
  s.x_dist.resize(n, dim);
  s.one_hot = MatrixF::Zero(n, num_gauss);
  std::uniform_int_distribution<int32> pick(0, num_gauss - 1);
  for (int32 t = 0; t < n; ++t) {
    const int32 m = pick(rng);
    VectorD x(dim);
    for (int32 i = 0; i < dim; ++i)
      x(i) = means(m, i) + std::sqrt(vars(m, i)) * g(rng);
    s.x.row(t) = x.cast<float>().transpose();
    s.x_dist.row(t) = (s.a * x + s.b).cast<float>().transpose();
    s.one_hot(t, m) = 1.0f;
  }
  return s;
}

MatrixD Identity(int32 dim) {
  MatrixD w = MatrixD::Zero(dim, dim + 1);
  w.leftCols(dim).setIdentity();
  return w;
}

MatrixD TrueInverse(const DistortedData &s) {
  const int32 dim = static_cast<int32>(s.a.rows());
  MatrixD w(dim, dim + 1);
  const MatrixD a_inv = s.a.inverse();
  w.leftCols(dim) = a_inv;
  w.col(dim) = -a_inv * s.b;
  return w;
}

TEST(Fmllr, InvertsKnownAffineMapWithKnownComponents) {
  const int32 dim = 4;
  DistortedData s = MakeDistortedData(dim, 8, 40000, 1);
  FmllrDiagGmmAccs accs(dim);
  accs.AccumulateFromPosteriors(s.gmm, s.x_dist, s.one_hot);
  EXPECT_NEAR(accs.beta(), 40000, 1e-6);
  FmllrOptions opts;
  MatrixD w = Identity(dim);
  double impr;
  std::vector<double> objf;
  ASSERT_TRUE(accs.Update(opts, &w, &impr, &objf));
  // Sampling error only (40000 frames): every element within 0.02.
  EXPECT_LT((w - TrueInverse(s)).cwiseAbs().maxCoeff(), 0.02)
      << "estimated\n" << w << "\ntrue\n" << TrueInverse(s);
  ASSERT_EQ(objf.size(), 41u);
  for (size_t k = 1; k < objf.size(); ++k)
    EXPECT_GE(objf[k], objf[k - 1] - 1e-9 * std::abs(objf[k - 1]))
        << "iteration " << k;
  EXPECT_GT(impr, 0.0);
  EXPECT_NEAR(objf.back() - objf.front(), impr, 1e-6 * std::abs(impr));
}

TEST(Fmllr, EmPassesWithGmmPosteriorsInvertTheMap) {
  // As a recipe does it: posteriors from the model on the current
  // features, estimate, apply, repeat, composing the transforms.
  const int32 dim = 3;
  DistortedData s = MakeDistortedData(dim, 6, 30000, 2);
  MatrixD total = Identity(dim);
  MatrixF feats = s.x_dist;
  double prev_like = -1e30;
  for (int32 pass = 0; pass < 4; ++pass) {
    FmllrDiagGmmAccs accs(dim);
    accs.AccumulateFromGmm(s.gmm, feats, nullptr);
    MatrixD w = Identity(dim);
    double impr;
    ASSERT_TRUE(accs.Update(FmllrOptions(), &w, &impr, nullptr));
    MatrixF c;
    ComposeTransforms(w.cast<float>(), total.cast<float>(), true, &c);
    total = c.cast<double>();
    feats = ((s.x_dist.cast<double>() * total.leftCols(dim).transpose())
                 .rowwise() + total.col(dim).transpose()).cast<float>();
    // The data log-likelihood including the Jacobian rises every pass.
    VectorF ll;
    s.gmm.LogLikelihood(feats, &ll);
    const double like = ll.cast<double>().mean() +
                        std::log(std::abs(total.leftCols(dim).determinant()));
    EXPECT_GT(like, prev_like - 1e-6) << "pass " << pass;
    prev_like = like;
  }
  // Components overlap a little, so allow 0.05 per element.
  EXPECT_LT((total - TrueInverse(s)).cwiseAbs().maxCoeff(), 0.05)
      << "estimated\n" << total << "\ntrue\n" << TrueInverse(s);
}

TEST(Fmllr, GradientVanishesAtTheEstimate) {
  // dQ/dW = beta [A^{-T} 0] + K - [w_i G_i]_i is zero at the optimum; the
  // finite-difference derivative of FmllrAuxf agrees with the formula.
  const int32 dim = 3;
  DistortedData s = MakeDistortedData(dim, 5, 5000, 6);
  FmllrDiagGmmAccs accs(dim);
  accs.AccumulateFromGmm(s.gmm, s.x_dist, nullptr);
  MatrixD w = Identity(dim);
  double impr;
  ASSERT_TRUE(accs.Update(FmllrOptions(), &w, &impr, nullptr));
  auto gradient = [&](const MatrixD &x) {
    MatrixD g = accs.K();
    g.leftCols(dim) += accs.beta() * x.leftCols(dim).inverse().transpose();
    for (int32 i = 0; i < dim; ++i)
      g.row(i) -= (accs.G()[i] * x.row(i).transpose()).transpose();
    return g;
  };
  const MatrixD g = gradient(w);
  // Relative to the size of its terms (beta per element): below 1e-6.
  EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-6 * accs.beta()) << g;
  // The formula against central differences of the auxiliary function at
  // another point (tolerance 1e-4 relative).
  const MatrixD x = 0.5 * (w + Identity(dim));
  const MatrixD gx = gradient(x);
  const double h = 1e-5;
  for (int32 i = 0; i < dim; ++i)
    for (int32 j = 0; j <= dim; ++j) {
      MatrixD p = x, m = x;
      p(i, j) += h;
      m(i, j) -= h;
      const double fd = (FmllrAuxf(accs.beta(), accs.K(), accs.G(), p) -
                         FmllrAuxf(accs.beta(), accs.K(), accs.G(), m)) /
                        (2 * h);
      EXPECT_NEAR(fd, gx(i, j), 1e-4 * (std::abs(gx(i, j)) + accs.beta()));
    }
}

TEST(Fmllr, TooFewFramesKeepTheIdentity) {
  const int32 dim = 3;
  DistortedData s = MakeDistortedData(dim, 4, 100, 3);
  FmllrDiagGmmAccs accs(dim);
  accs.AccumulateFromGmm(s.gmm, s.x_dist, nullptr);
  FmllrOptions opts;  // min_count 500
  MatrixD w = Identity(dim);
  double impr = 1.0;
  EXPECT_FALSE(accs.Update(opts, &w, &impr, nullptr));
  EXPECT_EQ(w, Identity(dim));
  EXPECT_EQ(impr, 0.0);
}

TEST(Fmllr, WeightsScaleTheCount) {
  const int32 dim = 2;
  DistortedData s = MakeDistortedData(dim, 2, 50, 4);
  FmllrDiagGmmAccs a(dim), b(dim);
  VectorF w = VectorF::Constant(50, 0.5f);
  a.AccumulateFromGmm(s.gmm, s.x_dist, &w);
  b.AccumulateFromGmm(s.gmm, s.x_dist, nullptr);
  EXPECT_NEAR(a.beta(), 0.5 * b.beta(), 1e-9);
  EXPECT_TRUE(a.K().isApprox(0.5 * b.K(), 1e-9));
  EXPECT_TRUE(a.G()[1].isApprox(0.5 * b.G()[1], 1e-9));
}

TEST(Fmllr, OffsetAndDiagonalUpdates) {
  const int32 dim = 3;
  DistortedData s = MakeDistortedData(dim, 5, 30000, 5);
  // Offset only: x' = x + b.
  {
    MatrixF shifted = s.x.rowwise() + s.b.cast<float>().transpose();
    FmllrDiagGmmAccs accs(dim);
    accs.AccumulateFromPosteriors(s.gmm, shifted, s.one_hot);
    FmllrOptions opts;
    opts.update_type = "offset";
    MatrixD w = Identity(dim);
    double impr;
    ASSERT_TRUE(accs.Update(opts, &w, &impr, nullptr));
    EXPECT_GT(impr, 0.0);
    EXPECT_TRUE(w.leftCols(dim).isIdentity());
    EXPECT_LT((w.col(dim) + s.b).cwiseAbs().maxCoeff(), 0.03);
  }
  // Diagonal: x' = D x + b.
  {
    VectorD d(dim);
    d << 1.5, 0.7, 1.2;
    MatrixF scaled = ((s.x.cast<double>() * d.asDiagonal()).rowwise() +
                      s.b.transpose()).cast<float>();
    FmllrDiagGmmAccs accs(dim);
    accs.AccumulateFromPosteriors(s.gmm, scaled, s.one_hot);
    FmllrOptions opts;
    opts.update_type = "diag";
    MatrixD w = Identity(dim);
    double impr;
    ASSERT_TRUE(accs.Update(opts, &w, &impr, nullptr));
    EXPECT_GT(impr, 0.0);
    for (int32 i = 0; i < dim; ++i) {
      EXPECT_NEAR(w(i, i), 1.0 / d(i), 0.02);
      EXPECT_NEAR(w(i, dim), -s.b(i) / d(i), 0.05);
    }
  }
}

TEST(Fmllr, OptionsValidate) {
  FmllrOptions opts;
  opts.update_type = "fancy";
  EXPECT_THROW(opts.Validate(), Error);
}

}  // namespace
}  // namespace lipkit
