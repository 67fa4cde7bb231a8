// transform/mllt-test.cc -- MLLT on data from diagonal Gaussians rotated by a
// known rotation.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include "transform/mllt.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "base/log.h"

namespace lipkit {
namespace {

MatrixD RandomRotation(int32 dim, std::mt19937 *rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  MatrixD m(dim, dim);
  for (int32 i = 0; i < dim; ++i)
    for (int32 j = 0; j < dim; ++j) m(i, j) = g(*rng);
  Eigen::HouseholderQR<MatrixD> qr(m);
  return qr.householderQ() * MatrixD::Identity(dim, dim);
}

// Classes with diagonal covariances in x; the data are y = R x and each
// class's model is the single diagonal Gaussian N(R mu, diag(var)), i.e.
// the semi-tied model with transform R^T.  Returns the accumulated stats.
MlltAccs MakeStats(const MatrixD &r, int32 num_classes, int32 n,
                   std::mt19937 *rng) {
  const int32 dim = static_cast<int32>(r.rows());
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.1, 4.0);
  MlltAccs accs(dim);
  for (int32 c = 0; c < num_classes; ++c) {
    VectorD mu(dim), var(dim);
    for (int32 i = 0; i < dim; ++i) {
      mu(i) = 3.0 * g(*rng);
      var(i) = u(*rng);
    }
    MatrixF y(n, dim);
    for (int32 t = 0; t < n; ++t) {
      VectorD x(dim);
      for (int32 i = 0; i < dim; ++i) x(i) = mu(i) + std::sqrt(var(i)) * g(*rng);
      y.row(t) = (r * x).cast<float>().transpose();
    }
    DiagGmm gmm(1, dim);
    gmm.SetParams(VectorD::Ones(1), (r * mu).transpose(), var.transpose());
    accs.AccumulateFromGmm(gmm, y, nullptr);
  }
  return accs;
}

TEST(Mllt, RecoversKnownRotation) {
  std::mt19937 rng(17);
  const int32 dim = 4;
  const MatrixD r = RandomRotation(dim, &rng);
  MlltAccs accs = MakeStats(r, 8, 20000, &rng);
  EXPECT_NEAR(accs.beta(), 8 * 20000, 1e-6);
  MatrixD a = MatrixD::Identity(dim, dim);
  double impr;
  std::vector<double> objf;
  MlltUpdate(accs.beta(), accs.G(), 200, &a, &impr, &objf);
  EXPECT_GT(impr, 0.0);
  // A R should be the identity up to the sign and order of rows: every row
  // has one entry of magnitude 1 (within 0.03) and the rest below 0.03.
  const MatrixD p = a * r;
  std::vector<int32> used(dim, 0);
  for (int32 i = 0; i < dim; ++i) {
    Eigen::Index j;
    const double big = p.row(i).cwiseAbs().maxCoeff(&j);
    EXPECT_NEAR(big, 1.0, 0.03) << "row " << i << ": " << p.row(i);
    used[j]++;
    for (int32 k = 0; k < dim; ++k)
      if (k != j) {
        EXPECT_LT(std::abs(p(i, k)), 0.03) << "row " << i << ": " << p.row(i);
      }
  }
  for (int32 j = 0; j < dim; ++j) EXPECT_EQ(used[j], 1);
  // The auxiliary function never falls from one sweep to the next.
  ASSERT_EQ(objf.size(), 201u);
  for (size_t k = 1; k < objf.size(); ++k)
    EXPECT_GE(objf[k], objf[k - 1] - 1e-9 * std::abs(objf[k - 1]))
        << "iteration " << k;
  EXPECT_GT(objf[1], objf[0]);
  EXPECT_NEAR(objf.back() - objf.front(), impr, 1e-6 * std::abs(impr));
}

TEST(Mllt, GradientVanishesAtTheEstimate) {
  // dQ/dA = beta A^{-T} - [a_i G_i]_i is zero at the optimum (below 1e-6
  // of beta per element).
  std::mt19937 rng(19);
  const int32 dim = 3;
  MlltAccs accs = MakeStats(RandomRotation(dim, &rng), 5, 5000, &rng);
  MatrixD a = MatrixD::Identity(dim, dim);
  double impr;
  MlltUpdate(accs.beta(), accs.G(), 200, &a, &impr, nullptr);
  MatrixD g = accs.beta() * a.inverse().transpose();
  for (int32 i = 0; i < dim; ++i)
    g.row(i) -= (accs.G()[i] * a.row(i).transpose()).transpose();
  EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-6 * accs.beta()) << g;
}

TEST(Mllt, IdentityIsOptimalForUnrotatedData) {
  std::mt19937 rng(23);
  const int32 dim = 3;
  MlltAccs accs = MakeStats(MatrixD::Identity(dim, dim), 5, 20000, &rng);
  MatrixD a = MatrixD::Identity(dim, dim);
  double impr;
  MlltUpdate(accs.beta(), accs.G(), 50, &a, &impr, nullptr);
  // Sampling noise only: the gain is tiny and A stays near +-I.
  EXPECT_LT(impr / accs.beta(), 1e-3);
  EXPECT_LT((a.cwiseAbs() - MatrixD::Identity(dim, dim)).cwiseAbs().maxCoeff(),
            0.03);
}

TEST(Mllt, ReadWriteAdd) {
  std::mt19937 rng(29);
  MlltAccs accs = MakeStats(RandomRotation(3, &rng), 3, 100, &rng);
  for (bool binary : {true, false}) {
    std::ostringstream os;
    accs.Write(os, binary);
    MlltAccs sum;
    std::istringstream is1(os.str()), is2(os.str());
    sum.Read(is1, binary, true);
    sum.Read(is2, binary, true);
    EXPECT_NEAR(sum.beta(), 2 * accs.beta(), 1e-9);
    for (int32 i = 0; i < 3; ++i)
      EXPECT_TRUE(sum.G()[i].isApprox(2 * accs.G()[i], binary ? 1e-12 : 1e-5))
          << (binary ? "binary" : "text");
    std::istringstream cut(os.str().substr(0, os.str().size() - 20));
    MlltAccs bad;
    EXPECT_THROW(bad.Read(cut, binary, false), Error);
  }
  std::ostringstream os;
  MlltAccs(2).Write(os, true);
  std::istringstream is(os.str());
  EXPECT_THROW(accs.Read(is, true, true), Error);
}

TEST(Mllt, RandPruneIsUnbiased) {
  // Eight overlapping components: many posteriors fall below 0.25; the
  // pruned statistics keep the count in expectation (within 1%).
  std::mt19937 rng(31);
  std::normal_distribution<double> g(0.0, 1.0);
  const int32 dim = 2, num_gauss = 8, n = 20000;
  MatrixD means(num_gauss, dim);
  for (int32 m = 0; m < num_gauss; ++m)
    for (int32 i = 0; i < dim; ++i) means(m, i) = 0.5 * g(rng);
  DiagGmm gmm(num_gauss, dim);
  gmm.SetParams(VectorD::Constant(num_gauss, 1.0 / num_gauss), means,
                MatrixD::Ones(num_gauss, dim));
  MatrixF x(n, dim);
  for (int32 t = 0; t < n; ++t)
    for (int32 i = 0; i < dim; ++i) x(t, i) = static_cast<float>(g(rng));
  MlltAccs exact(dim), pruned(dim);
  pruned.SetRandPrune(0.25f, 1);
  exact.AccumulateFromGmm(gmm, x, nullptr);
  pruned.AccumulateFromGmm(gmm, x, nullptr);
  EXPECT_NEAR(pruned.beta(), exact.beta(), 0.01 * exact.beta());
  EXPECT_NE(pruned.beta(), exact.beta());
  EXPECT_TRUE(pruned.G()[0].isApprox(exact.G()[0], 0.02));
}

TEST(Mllt, RejectsEmptyStatistics) {
  MlltAccs accs(3);
  MatrixD a = MatrixD::Identity(3, 3);
  double impr;
  EXPECT_THROW(MlltUpdate(accs.beta(), accs.G(), 10, &a, &impr, nullptr),
               Error);
}

}  // namespace
}  // namespace lipkit
