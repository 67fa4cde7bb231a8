// tree/tree-stats-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "tree/tree-stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "base/log.h"
#include "util/io-funcs.h"

namespace lipkit {
namespace {

BuildTreeStats RandomStats(int32 dim, int32 num_events, uint32 seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  TreeStatsAccumulator acc;
  for (int32 e = 0; e < num_events; ++e) {
    EventType ev = {{kPdfClass, e % 3}, {0, e / 3 % 5}, {1, 1 + e / 15}, {2, e % 7}};
    GaussStats &g = acc.StatsFor(ev, dim, 0.01f);
    for (int32 t = 0; t < 5; ++t) {
      std::vector<float> x(dim);
      for (auto &v : x) v = gauss(rng) * 3.0f + 1.0f;
      g.AddFrame(x.data(), 1.0);
    }
  }
  BuildTreeStats stats;
  acc.Get(&stats);
  return stats;
}

TEST(GaussStats, ObjfIsTheClosedFormGaussianLogLikelihood) {
  // -0.5 n (d (1 + log 2 pi) + sum_d log var_d), var the ML variance:
  // computed here from the frames directly; relative tolerance 1e-10.
  std::vector<std::vector<float>> frames = {{1, 2}, {3, -1}, {0.5, 4}, {2, 2}};
  GaussStats g(2, 0.01f);
  for (const auto &f : frames) g.AddFrame(f.data(), 1.0);
  double sum_log_var = 0;
  for (int d = 0; d < 2; ++d) {
    double m = 0, v = 0;
    for (const auto &f : frames) m += f[d] / 4.0;
    for (const auto &f : frames) v += (f[d] - m) * (f[d] - m) / 4.0;
    sum_log_var += std::log(v);
  }
  double want = -0.5 * 4 * (2 * (1 + std::log(2 * M_PI)) + sum_log_var);
  EXPECT_NEAR(g.Objf(), want, 1e-10 * std::fabs(want));
}

TEST(GaussStats, VarianceFloorApplies) {
  // Identical frames: variance 0, floored at 0.5 -> objf uses log 0.5.
  GaussStats g(1, 0.5f);
  float x = 3.0f;
  for (int i = 0; i < 10; ++i) g.AddFrame(&x, 1.0);
  double want = -0.5 * 10 * (1 + std::log(2 * M_PI) + std::log(0.5));
  EXPECT_NEAR(g.Objf(), want, 1e-9);
  EXPECT_EQ(GaussStats().Objf(), 0.0);
}

TEST(BuildTreeStats, BinaryRoundTripIsExact) {
  BuildTreeStats stats = RandomStats(3, 40, 1), back;
  std::ostringstream os;
  WriteBuildTreeStats(os, true, stats);
  std::istringstream is(os.str());
  ReadBuildTreeStats(is, true, &back);
  ASSERT_EQ(back.size(), stats.size());
  for (size_t i = 0; i < stats.size(); ++i) {
    EXPECT_EQ(back[i].first, stats[i].first);
    EXPECT_EQ(back[i].second.Count(), stats[i].second.Count());
    EXPECT_EQ(back[i].second.Sum(), stats[i].second.Sum());
    EXPECT_EQ(back[i].second.SumSq(), stats[i].second.SumSq());
    EXPECT_EQ(back[i].second.VarFloor(), stats[i].second.VarFloor());
  }
}

TEST(BuildTreeStats, TextRoundTripWithinPrintedPrecision) {
  // Text matrices print 6 significant digits, as Kaldi's do: relative
  // tolerance 5e-6 (half a unit in the sixth digit).
  BuildTreeStats stats = RandomStats(2, 20, 2), back;
  std::ostringstream os;
  WriteBuildTreeStats(os, false, stats);
  std::istringstream is(os.str());
  ReadBuildTreeStats(is, false, &back);
  ASSERT_EQ(back.size(), stats.size());
  for (size_t i = 0; i < stats.size(); ++i) {
    EXPECT_EQ(back[i].first, stats[i].first);
    EXPECT_NEAR(back[i].second.Count(), stats[i].second.Count(), 1e-6);
    for (int d = 0; d < 2; ++d) {
      double s = stats[i].second.SumSq()[d];
      EXPECT_NEAR(back[i].second.SumSq()[d], s, 5e-6 * std::fabs(s));
    }
  }
}

TEST(BuildTreeStats, TruncatedInputThrowsNamingTheEvent) {
  BuildTreeStats stats = RandomStats(3, 10, 3), back;
  std::ostringstream os;
  WriteBuildTreeStats(os, true, stats);
  std::string bytes = os.str();
  std::istringstream is(bytes.substr(0, bytes.size() / 2));
  try {
    ReadBuildTreeStats(is, true, &back);
    FAIL() << "expected an error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("event "), std::string::npos) << e.what();
  }
}

TEST(TreeStatsAccumulator, SumsAndRejectsOtherDimensions) {
  BuildTreeStats a = RandomStats(3, 10, 4), b = RandomStats(3, 10, 5);
  TreeStatsAccumulator acc;
  acc.Add(a, "a");
  acc.Add(b, "b");
  BuildTreeStats sum;
  acc.Get(&sum);
  EXPECT_EQ(sum.size(), 10u);  // the same events
  EXPECT_NEAR(SumStats(sum).Count(), SumStats(a).Count() + SumStats(b).Count(), 1e-9);
  BuildTreeStats c = RandomStats(4, 2, 6);
  EXPECT_THROW(acc.Add(c, "c"), Error);
}

}  // namespace
}  // namespace lipkit
