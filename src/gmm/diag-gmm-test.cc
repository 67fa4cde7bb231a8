// gmm/diag-gmm-test.cc -- likelihoods against the direct formula, EM on
// data drawn from known mixtures, mixing up, I/O.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).

// GCC 12 with AVX-512 reports false (maybe-)uninitialized warnings inside
// Eigen's vectorised reductions.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include "gmm/diag-gmm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "gmm/am-diag-gmm.h"
#include "gmm/mle-diag-gmm.h"

namespace lipkit {
namespace {

// Samples n frames from a mixture (rows of means/vars are components).
MatrixF Sample(const VectorD &w, const MatrixD &means, const MatrixD &vars,
               int32 n, std::mt19937 *rng) {
  std::discrete_distribution<int> pick(w.data(), w.data() + w.size());
  std::normal_distribution<double> g(0.0, 1.0);
  MatrixF x(n, means.cols());
  for (int32 t = 0; t < n; ++t) {
    int m = pick(*rng);
    for (int32 i = 0; i < means.cols(); ++i)
      x(t, i) = static_cast<float>(means(m, i) + std::sqrt(vars(m, i)) * g(*rng));
  }
  return x;
}

TEST(DiagGmm, LogLikelihoodsMatchDirectFormula) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  VectorD w(3);
  w << 0.2, 0.3, 0.5;
  MatrixD means = MatrixD::Random(3, 4) * 3.0, vars(3, 4);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) vars(i, j) = u(rng);
  DiagGmm gmm;
  gmm.Resize(3, 4);
  gmm.SetParams(w, means, vars);
  MatrixF x = Sample(w, means, vars, 50, &rng);
  MatrixF ll;
  gmm.LogLikelihoods(x, &ll);
  for (int32 t = 0; t < 50; ++t)
    for (int32 m = 0; m < 3; ++m) {
      double want = std::log(w[m]);
      for (int32 i = 0; i < 4; ++i) {
        double d = x(t, i) - means(m, i);
        want -= 0.5 * (std::log(2 * M_PI * vars(m, i)) + d * d / vars(m, i));
      }
      // Float arithmetic on values of order 10.
      EXPECT_NEAR(ll(t, m), want, 1e-4) << t << " " << m;
    }
}

// EM from a perturbed start on 20000 frames of a known 2-component mixture.
TEST(MleDiagGmm, RecoversKnownMeansAndVariancesAndLikelihoodNeverDecreases) {
  std::mt19937 rng(7);
  VectorD w(2);
  w << 0.4, 0.6;
  MatrixD means(2, 3), vars(2, 3);
  means << -2.0, 0.0, 3.0, 2.0, 1.0, -1.0;
  vars << 0.5, 1.0, 2.0, 1.5, 0.3, 0.8;
  MatrixF x = Sample(w, means, vars, 20000, &rng);
  DiagGmm gmm;
  gmm.Resize(2, 3);
  MatrixD init_means = means.array() + 0.8, init_vars = MatrixD::Ones(2, 3) * 2.0;
  VectorD init_w = VectorD::Constant(2, 0.5);
  gmm.SetParams(init_w, init_means, init_vars);
  double prev = -1e300;
  MleDiagGmmOptions opts;
  for (int iter = 0; iter < 30; ++iter) {
    AccumDiagGmm acc(2, 3);
    double like = acc.AccumulateFromGmm(gmm, x, nullptr) / x.rows();
    // EM guarantees a non-decreasing likelihood; allow float rounding.
    EXPECT_GE(like, prev - 1e-6) << "iteration " << iter;
    prev = like;
    double change, count;
    int32 floored, removed;
    MleDiagGmmUpdate(opts, acc, &gmm, &change, &count, &floored, &removed);
    EXPECT_GE(change, -1e-6 * count);
    EXPECT_NEAR(count, 20000.0, 1e-3);
  }
  MatrixD got_means, got_vars;
  gmm.GetMeans(&got_means);
  gmm.GetVars(&got_vars);
  // Standard errors are about sqrt(var / 8000) < 0.02; 0.06 is 3 of them.
  for (int m = 0; m < 2; ++m) {
    EXPECT_NEAR(gmm.weights()[m], w[m], 0.02);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(got_means(m, i), means(m, i), 0.06) << m << " " << i;
      EXPECT_NEAR(got_vars(m, i), vars(m, i), 0.1 * vars(m, i)) << m << " " << i;
    }
  }
}

TEST(MleDiagGmm, FloorsVariances) {
  MatrixF x(100, 2);
  for (int t = 0; t < 100; ++t) x.row(t) << 1.0f, static_cast<float>(t % 2);
  DiagGmm gmm(1, 2);
  AccumDiagGmm acc(1, 2);
  acc.AccumulateFromGmm(gmm, x, nullptr);
  MleDiagGmmOptions opts;
  opts.min_variance = 0.01f;
  double change, count;
  int32 floored, removed;
  MleDiagGmmUpdate(opts, acc, &gmm, &change, &count, &floored, &removed);
  MatrixD vars;
  gmm.GetVars(&vars);
  EXPECT_EQ(floored, 1);
  EXPECT_NEAR(vars(0, 0), 0.01, 1e-6);
  EXPECT_NEAR(vars(0, 1), 0.25, 1e-6);
}

TEST(DiagGmm, SplitKeepsWeightsAndRoundTrips) {
  std::mt19937 rng(3);
  DiagGmm gmm(1, 3);
  gmm.Split(5, 0.01f, &rng);
  EXPECT_EQ(gmm.NumGauss(), 5);
  EXPECT_NEAR(gmm.weights().cast<double>().sum(), 1.0, 1e-6);
  MatrixD means;
  gmm.GetMeans(&means);
  EXPECT_GT((means.row(0) - means.row(1)).norm(), 0.0);
  for (bool binary : {false, true}) {
    std::ostringstream os;
    gmm.Write(os, binary);
    std::istringstream is(os.str());
    DiagGmm g2;
    g2.Read(is, binary);
    MatrixD m2;
    g2.GetMeans(&m2);
    EXPECT_LT((m2 - means).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_LT((g2.gconsts() - gmm.gconsts()).cwiseAbs().maxCoeff(), 1e-4);
  }
}

TEST(AmDiagGmm, StackedLikelihoodsEqualPerPdf) {
  std::mt19937 rng(5);
  AmDiagGmm am;
  am.Init(4, VectorD::Zero(3), VectorD::Ones(3));
  VectorD occs = VectorD::Constant(4, 1000.0);
  occs[2] = 10.0;  // too few frames to split with min_count 20
  am.SplitByCount(occs, 12, 0.5f, 0.2f, 20.0f, &rng);
  EXPECT_EQ(am.GetPdf(2).NumGauss(), 1);
  EXPECT_EQ(am.NumGauss(), 12);
  MatrixF x = MatrixF::Random(7, 3);
  MatrixF ll;
  am.LogLikelihoods(x, {3, 0, 2}, &ll);
  ASSERT_EQ(ll.cols(), 3);
  std::vector<int32> pdfs = {3, 0, 2};
  for (int j = 0; j < 3; ++j) {
    VectorF want;
    am.GetPdf(pdfs[j]).LogLikelihood(x, &want);
    for (int t = 0; t < 7; ++t) EXPECT_NEAR(ll(t, j), want[t], 1e-4);
  }
}

TEST(AccumAmDiagGmm, RoundTripAndAdd) {
  AmDiagGmm am;
  am.Init(2, VectorD::Zero(2), VectorD::Ones(2));
  AccumAmDiagGmm acc;
  acc.Init(am);
  MatrixF x = MatrixF::Random(5, 2);
  acc.GetAcc(1).AccumulateFromGmm(am.GetPdf(1), x, nullptr);
  for (bool binary : {false, true}) {
    std::ostringstream os;
    acc.Write(os, binary);
    std::istringstream is(os.str() + os.str());
    AccumAmDiagGmm sum;
    sum.Read(is, binary, false);
    sum.Read(is, binary, true);
    EXPECT_NEAR(sum.TotalOccupancy(), 10.0, 1e-6);
    EXPECT_NEAR(sum.GetAcc(1).mean_accs()(0, 0),
                2 * acc.GetAcc(1).mean_accs()(0, 0), 1e-5);
  }
}

}  // namespace
}  // namespace lipkit

namespace lipkit {
namespace {

// A model of 6 pdfs, 1 Gaussian each, fitted to data with 4 clusters per
// pdf; occupancies from 50 to 5000 frames.
struct MixupSetup {
  AmDiagGmm am;
  VectorD occs;
  std::vector<MatrixF> data;
};

MixupSetup MakeMixupSetup() {
  MixupSetup s;
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  const int32 num_pdfs = 6, dim = 3;
  s.am.Init(num_pdfs, VectorD::Zero(dim), VectorD::Ones(dim));
  s.occs.resize(num_pdfs);
  for (int32 p = 0; p < num_pdfs; ++p) {
    int32 n = p == 0 ? 50 : 1000 * p;
    MatrixF x(n, dim);
    for (int32 t = 0; t < n; ++t)
      for (int32 i = 0; i < dim; ++i)
        x(t, i) = static_cast<float>(4.0 * (t % 4) - 6.0 + g(rng) + p);
    VectorD mean = x.cast<double>().colwise().mean().transpose();
    VectorD var = (x.cast<double>().rowwise() - mean.transpose())
                      .array().square().colwise().mean().transpose();
    DiagGmm gmm(1, dim);
    gmm.SetParams(VectorD::Ones(1), mean.transpose(), var.transpose());
    s.am.GetPdf(p) = gmm;
    s.occs[p] = n;
    s.data.push_back(x);
  }
  return s;
}

double TotalLogLike(const AmDiagGmm &am, const std::vector<MatrixF> &data) {
  double total = 0.0;
  for (size_t p = 0; p < data.size(); ++p) {
    VectorF ll;
    am.GetPdf(static_cast<int32>(p)).LogLikelihood(data[p], &ll);
    for (Eigen::Index t = 0; t < ll.size(); ++t) total += ll[t];
  }
  return total;
}

TEST(AmDiagGmm, MixUpReachesTargetAndEmImproves) {
  MixupSetup s = MakeMixupSetup();
  std::mt19937 rng(1);
  double before = TotalLogLike(s.am, s.data);
  s.am.SplitByCount(s.occs, 20, 0.01f, 0.2f, 20.0f, &rng);
  EXPECT_EQ(s.am.NumGauss(), 20);
  // pdf 0 (50 frames) can hold at most 2 Gaussians of 20 frames.
  EXPECT_LE(s.am.GetPdf(0).NumGauss(), 2);
  double after = TotalLogLike(s.am, s.data);
  ASSERT_TRUE(std::isfinite(after));
  // Splitting alone changes the likelihood little (perturbation 0.01 sd):
  // within 0.1% of the frames' total.
  EXPECT_NEAR(after, before, 1e-3 * std::fabs(before));
  for (int32 p = 0; p < s.am.NumPdfs(); ++p)
    EXPECT_NEAR(s.am.GetPdf(p).weights().cast<double>().sum(), 1.0, 1e-5);
  // Five EM iterations on the split model gain over the single Gaussians.
  MleDiagGmmOptions opts;
  for (int iter = 0; iter < 5; ++iter)
    for (int32 p = 0; p < s.am.NumPdfs(); ++p) {
      AccumDiagGmm acc(s.am.GetPdf(p).NumGauss(), 3);
      acc.AccumulateFromGmm(s.am.GetPdf(p), s.data[p], nullptr);
      double objf, count;
      int32 floored, removed;
      MleDiagGmmUpdate(opts, acc, &s.am.GetPdf(p), &objf, &count, &floored, &removed);
    }
  EXPECT_GT(TotalLogLike(s.am, s.data), before + 0.1 * s.occs.sum());
}

TEST(AmDiagGmm, MixDownReachesTargetAndKeepsMoments) {
  MixupSetup s = MakeMixupSetup();
  std::mt19937 rng(2);
  s.am.SplitByCount(s.occs, 30, 0.5f, 0.2f, 20.0f, &rng);
  ASSERT_EQ(s.am.NumGauss(), 30);
  MatrixD means_before;
  s.am.GetPdf(5).GetMeans(&means_before);
  VectorD w_before = s.am.GetPdf(5).weights().cast<double>();
  VectorD mean_before = means_before.transpose() * w_before;
  s.am.MergeByCount(s.occs, 12, 0.2f, 20.0f);
  EXPECT_EQ(s.am.NumGauss(), 12);
  ASSERT_TRUE(std::isfinite(TotalLogLike(s.am, s.data)));
  // Merging keeps each pdf's overall mean (first moments add up), 1e-5.
  MatrixD means_after;
  s.am.GetPdf(5).GetMeans(&means_after);
  VectorD mean_after = means_after.transpose() * s.am.GetPdf(5).weights().cast<double>();
  EXPECT_LT((mean_after - mean_before).cwiseAbs().maxCoeff(), 1e-5);
  // Merging a GMM into one Gaussian gives the moment-matched Gaussian.
  DiagGmm one = s.am.GetPdf(5);
  one.Merge(1);
  MatrixD m1;
  one.GetMeans(&m1);
  EXPECT_LT((m1.row(0).transpose() - mean_before).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_NEAR(one.weights()[0], 1.0, 1e-6);
}

}  // namespace
}  // namespace lipkit
