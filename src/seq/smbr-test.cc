// seq/smbr-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "seq/smbr.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hmm/hmm-topology.h"
#include "hmm/transition-model.h"
#include "seq/den-graph.h"
#include "seq/phone-lm.h"

namespace lipkit {
namespace {

// Four nodes over three pdfs (two nodes share pdf 1), with self-loops, a
// skip, two entry and two exit nodes.
DenGraph TinyGraph() {
  DenGraph g;
  g.num_pdfs = 3;
  g.node_pdf = {0, 1, 2, 1};
  g.node_phone = {1, 1, 2, 2};
  g.initial = {0.6, 0.0, 0.4, 0.0};
  g.final_prob = {0.0, 0.3, 0.1, 0.5};
  g.SetArcs({0, 0, 0, 1, 1, 2, 2, 3, 3}, {0, 1, 3, 1, 2, 2, 3, 3, 0},
            {0.5, 0.3, 0.2, 0.4, 0.3, 0.6, 0.3, 0.2, 0.3});
  g.Check();
  return g;
}

MatrixF RandomLoglikes(int32 T, int32 P, uint32 seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(-5.0, 8.0);
  MatrixF m(T, P);
  for (int32 t = 0; t < T; t++)
    for (int32 p = 0; p < P; p++) m(t, p) = gauss(rng);
  return m;
}

// Every path of T frames, enumerated: posteriors, E[A | s_t = s] and E[A].
struct Brute {
  MatrixD gamma, c;
  double c_avg = 0.0, log_z = 0.0;
};

Brute BruteForce(const DenGraph &g, const MatrixF &ll,
                 const std::vector<int32> &ref, double scale) {
  const int32 T = ll.rows(), N = g.NumNodes();
  MatrixD a = MatrixD::Zero(N, N);
  for (int32 i = 0; i < N; i++)
    for (int32 k = g.arc_begin[i]; k < g.arc_begin[i + 1]; k++)
      a(i, g.arc_dest[k]) += g.arc_prob[k];
  Brute b;
  b.gamma.setZero(T, N);
  MatrixD gamma_acc = MatrixD::Zero(T, N);
  double z = 0.0, z_acc = 0.0;
  std::vector<int32> path(T, 0);
  int64 total = 1;
  for (int32 t = 0; t < T; t++) total *= N;
  for (int64 code = 0; code < total; code++) {
    int64 c = code;
    for (int32 t = 0; t < T; t++) {
      path[t] = c % N;
      c /= N;
    }
    double w = g.initial[path[0]] * g.final_prob[path[T - 1]];
    double acc = 0.0;
    for (int32 t = 0; t < T; t++) {
      if (t > 0) w *= a(path[t - 1], path[t]);
      w *= std::exp(scale * ll(t, g.node_pdf[path[t]]));
      acc += ref[t] >= 0 && g.node_pdf[path[t]] == ref[t];
    }
    if (w == 0.0) continue;
    z += w;
    z_acc += w * acc;
    for (int32 t = 0; t < T; t++) {
      b.gamma(t, path[t]) += w;
      gamma_acc(t, path[t]) += w * acc;
    }
  }
  b.c_avg = z_acc / z;
  b.log_z = std::log(z);
  b.c.setZero(T, N);
  for (int32 t = 0; t < T; t++)
    for (int32 j = 0; j < N; j++)
      if (b.gamma(t, j) > 0) b.c(t, j) = gamma_acc(t, j) / b.gamma(t, j);
  b.gamma /= z;
  return b;
}

TEST(Smbr, PosteriorsAndAccuraciesEqualBruteForceEnumeration) {
  const DenGraph g = TinyGraph();
  const int32 T = 6;
  const MatrixF ll = RandomLoglikes(T, 3, 11);
  const std::vector<int32> ref = {0, 0, 1, -1, 2, 1};
  for (double scale : {0.1, 1.0}) {
    SmbrResult r;
    MatrixF grad;
    MatrixD gamma, c;
    ASSERT_TRUE(ComputeSmbr(g, ll, ref, scale, &r, &grad, &gamma, &c));
    const Brute b = BruteForce(g, ll, ref, scale);
    EXPECT_NEAR(r.objective, b.c_avg, 1e-10);
    EXPECT_NEAR(r.log_prob, b.log_z, 1e-9);
    EXPECT_EQ(r.num_scored, 5.0);
    for (int32 t = 0; t < T; t++) {
      double sum = 0.0, expect_acc = 0.0;
      for (int32 j = 0; j < g.NumNodes(); j++) {
        EXPECT_NEAR(gamma(t, j), b.gamma(t, j), 1e-10) << t << " " << j;
        if (b.gamma(t, j) > 1e-12) {
          EXPECT_NEAR(c(t, j), b.c(t, j), 1e-8) << t << " " << j;
        }
        sum += gamma(t, j);
        expect_acc += gamma(t, j) * c(t, j);
      }
      EXPECT_NEAR(sum, 1.0, 1e-10);
      // sum_s gamma c = c_avg at every frame.
      EXPECT_NEAR(expect_acc, r.objective, 1e-9);
      // The derivative is scale * gamma (c - c_avg), summed per pdf.
      for (int32 p = 0; p < 3; p++) {
        double d = 0.0;
        for (int32 j = 0; j < g.NumNodes(); j++)
          if (g.node_pdf[j] == p)
            d += scale * b.gamma(t, j) * (b.c(t, j) - b.c_avg);
        EXPECT_NEAR(grad(t, p), d, 1e-6);
      }
    }
  }
}

// Central differences of the objective, in double around float inputs:
// the step is exactly representable, the tolerance covers O(eps^2) terms.
void CheckFiniteDifferences(const DenGraph &g, const MatrixF &ll,
                            const std::vector<int32> &ref, double scale) {
  SmbrResult r;
  MatrixF grad;
  ASSERT_TRUE(ComputeSmbr(g, ll, ref, scale, &r, &grad));
  const float eps = 1.0f / 64;
  double max_err = 0.0, max_grad = 0.0;
  for (int32 t = 0; t < ll.rows(); t++)
    for (int32 p = 0; p < ll.cols(); p++) {
      MatrixF plus = ll, minus = ll;
      plus(t, p) += eps;
      minus(t, p) -= eps;
      SmbrResult rp, rm;
      ASSERT_TRUE(ComputeSmbr(g, plus, ref, scale, &rp, nullptr));
      ASSERT_TRUE(ComputeSmbr(g, minus, ref, scale, &rm, nullptr));
      const double fd = (rp.objective - rm.objective) / (2.0 * eps);
      max_err = std::max(max_err, std::abs(fd - grad(t, p)));
      max_grad = std::max(max_grad, std::abs(static_cast<double>(grad(t, p))));
    }
  EXPECT_GT(max_grad, 1e-3);  // the test means something
  EXPECT_LT(max_err, 1e-4 + 1e-3 * max_grad);
}

TEST(Smbr, GradientEqualsFiniteDifferencesOnTinyGraph) {
  const DenGraph g = TinyGraph();
  CheckFiniteDifferences(g, RandomLoglikes(7, 3, 5), {0, 1, 1, 2, -1, 1, 0},
                         0.5);
}

// A graph built from a phone bigram and Kaldi's standard topology.
DenGraph BuiltGraph(TransitionModel *tm_out, PhoneLm *lm_out = nullptr,
                    const DenGraphOptions &opts = DenGraphOptions()) {
  HmmTopology topo = MakeStandardTopology({1, 2, 3}, {4});
  std::vector<TransitionModel::Tuple> tuples;
  int32 pdf = 0;
  for (int32 phone = 1; phone <= 4; phone++)
    for (int32 s = 0; s < topo.NumPdfClasses(phone); s++)
      tuples.push_back({phone, s, pdf++});
  TransitionModel tm(topo, tuples);
  PhoneLmOptions lm_opts;
  lm_opts.order = 2;
  PhoneLm lm;
  lm.Estimate({{4, 1, 2, 4}, {4, 3, 1, 4}, {4, 2, 2, 3, 4}}, lm_opts);
  DenGraph g;
  BuildDenGraph(tm, lm, opts, &g);
  if (tm_out) *tm_out = tm;
  if (lm_out) *lm_out = lm;
  return g;
}

TEST(DenGraph, OutgoingProbabilitiesSumToOne) {
  for (double skip : {0.0, 0.3}) {
  DenGraphOptions opts;
  opts.skip_prob = skip;
  opts.duration_scale = skip > 0 ? 0.6 : 1.0;
  PhoneLm lm;
  const DenGraph g = BuiltGraph(nullptr, &lm, opts);
  // 4 phones x 1 bigram state each (the state after p is (p)).
  EXPECT_EQ(g.NumNodes(), 3 * 3 + 5);
  double init = 0.0;
  for (int32 i = 0; i < g.NumNodes(); i++) {
    init += g.initial[i];
    double out = g.final_prob[i];
    for (int32 k = g.arc_begin[i]; k < g.arc_begin[i + 1]; k++)
      out += g.arc_prob[k];
    EXPECT_NEAR(out, 1.0, 1e-6) << "node " << i;
  }
  // The rest is the n-gram's mass for an empty utterance.
  EXPECT_NEAR(init + std::exp(lm.LogProb(lm.StartState(), PhoneLm::kEos)), 1.0,
              1e-12);
  }
}

TEST(DenGraph, SkipsAndDurationScaleShortenPhones) {
  // Phone 1 (3 states) takes 3 frames at least; with skips it can take 2,
  // and a shorter expected stay makes the self-loops less likely.
  DenGraphOptions opts;
  const DenGraph plain = BuiltGraph(nullptr, nullptr, opts);
  opts.skip_prob = 0.3;
  opts.duration_scale = 0.6;
  const DenGraph fast = BuiltGraph(nullptr, nullptr, opts);
  auto prob = [](const DenGraph &g, int32 i, int32 j) {
    double p = 0.0;
    for (int32 k = g.arc_begin[i]; k < g.arc_begin[i + 1]; k++)
      if (g.arc_dest[k] == j) p += g.arc_prob[k];
    return p;
  };
  // The copy of phone 1 is the first reached from <s> with pdfs 0, 1, 2.
  int32 first = -1;
  for (int32 i = 0; i < plain.NumNodes() && first < 0; i++)
    if (plain.node_pdf[i] == 0) first = i;
  ASSERT_GE(first, 0);
  EXPECT_NEAR(prob(plain, first, first), 0.75, 1e-6);
  EXPECT_NEAR(prob(fast, first, first), 1.0 - 0.25 / 0.6, 1e-6);
  EXPECT_EQ(prob(plain, first, first + 2), 0.0);
  EXPECT_NEAR(prob(fast, first, first + 2), 0.3 * 0.25 / 0.6, 1e-6);
}

TEST(DenGraph, PhonesWithTheSameHmmAndPdfsMapToOne) {
  // Phones 1..4 share one topology; 1 and 3 share pdfs, as do 2 and 4 except
  // that 4's last state has a pdf of its own.
  HmmTopology topo = MakeStandardTopology({1, 2, 3, 4}, {});
  std::vector<TransitionModel::Tuple> tuples;
  for (int32 s = 0; s < 3; s++) {
    tuples.push_back({1, s, s});
    tuples.push_back({3, s, s});
    tuples.push_back({2, s, 3 + s});
    tuples.push_back({4, s, s < 2 ? 3 + s : 6});
  }
  TransitionModel tm(topo, tuples);
  std::vector<int32> map;
  PdfEquivalentPhoneMap(tm, &map);
  EXPECT_EQ(map, std::vector<int32>({0, 1, 2, 1, 4}));
}

TEST(Smbr, GradientEqualsFiniteDifferencesOnBuiltGraph) {
  TransitionModel tm;
  const DenGraph g = BuiltGraph(&tm);
  const int32 T = 12, P = g.num_pdfs;
  std::vector<int32> ref(T);
  for (int32 t = 0; t < T; t++) ref[t] = (t * 5) % P;
  CheckFiniteDifferences(g, RandomLoglikes(T, P, 9), ref, 0.1);
}

TEST(Smbr, ExpectedAccuracyAtMostOneAndOneWhenCertain) {
  TransitionModel tm;
  const DenGraph g = BuiltGraph(&tm);
  const int32 T = 20, P = g.num_pdfs;
  for (uint32 seed = 1; seed <= 5; seed++) {
    std::vector<int32> ref(T);
    for (int32 t = 0; t < T; t++) ref[t] = (seed * 7 + t) % P;
    SmbrResult r;
    MatrixF grad;
    ASSERT_TRUE(ComputeSmbr(g, RandomLoglikes(T, P, seed), ref, 0.1, &r, &grad));
    EXPECT_LE(r.Accuracy(), 1.0 + 1e-12);
    EXPECT_GE(r.Accuracy(), 0.0);
  }
  // The reference is a path of the graph (silence, phone 1, silence, each
  // state for some frames) and the network is sure of it: every other pdf
  // is 1e4 below, so exp(0.1 * -1e4) leaves it no mass.
  std::vector<int32> ref;
  auto add = [&](int32 pdf, int32 n) { ref.insert(ref.end(), n, pdf); };
  add(9, 2); add(10, 1); add(11, 1); add(12, 1); add(13, 1);
  add(0, 3); add(1, 2); add(2, 2);
  add(9, 1); add(10, 2); add(11, 1); add(12, 1); add(13, 2);
  MatrixF ll = MatrixF::Constant(ref.size(), P, -1e4f);
  for (size_t t = 0; t < ref.size(); t++) ll(t, ref[t]) = 0.0f;
  SmbrResult r;
  MatrixF grad;
  ASSERT_TRUE(ComputeSmbr(g, ll, ref, 0.1, &r, &grad));
  EXPECT_NEAR(r.Accuracy(), 1.0, 1e-12);
  EXPECT_LT(grad.cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Smbr, FailsWithoutAPathOrWithNaN) {
  TransitionModel tm;
  const DenGraph g = BuiltGraph(&tm);
  SmbrResult r;
  MatrixF grad;
  // Two frames: every phone needs at least three.
  EXPECT_FALSE(ComputeSmbr(g, RandomLoglikes(2, g.num_pdfs, 1), {0, 0}, 0.1,
                           &r, &grad));
  MatrixF ll = RandomLoglikes(10, g.num_pdfs, 1);
  ll(3, 2) = std::nanf("");
  EXPECT_FALSE(ComputeSmbr(g, ll, std::vector<int32>(10, 0), 0.1, &r, &grad));
}

}  // namespace
}  // namespace lipkit
