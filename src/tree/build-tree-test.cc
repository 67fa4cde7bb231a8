// tree/build-tree-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "tree/build-tree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "base/log.h"

namespace lipkit {
namespace {

// Phones 1..4, three pdf classes each, context width 3.  Every frame is
// drawn from N(phone, 1) in each of 2 dims, except phone 2's pdf class 1
// when its right neighbour is 3 or 4: mean phone + 4.  `frames` frames per
// (left, centre, right, class).
BuildTreeStats SyntheticStats(int32 frames, uint32 seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  TreeStatsAccumulator acc;
  for (int32 l = 0; l <= 4; ++l)
    for (int32 c = 1; c <= 4; ++c)
      for (int32 r = 0; r <= 4; ++r)
        for (int32 pc = 0; pc < 3; ++pc) {
          EventType ev = {{kPdfClass, pc}, {0, l}, {1, c}, {2, r}};
          GaussStats &g = acc.StatsFor(ev, 2, 0.01f);
          float mean = c + ((c == 2 && pc == 1 && (r == 3 || r == 4)) ? 4.0f : 0.0f);
          for (int32 t = 0; t < frames; ++t) {
            float x[2] = {mean + gauss(rng), mean + gauss(rng)};
            g.AddFrame(x, 1.0);
          }
        }
  BuildTreeStats stats;
  acc.Get(&stats);
  return stats;
}

Questions SyntheticQuestions() {
  std::vector<std::vector<int32>> phone_qs = {{1}, {2}, {3}, {4}, {1, 2},
                                              {3, 4}, {1, 3}, {1, 2, 3, 4}};
  return CompileQuestions(phone_qs, 3, 3);
}

std::vector<TreeRoot> SyntheticRoots() {
  std::vector<TreeRoot> roots;
  for (int32 p = 1; p <= 4; ++p) {
    TreeRoot r;
    r.phones = {p};
    roots.push_back(r);
  }
  return roots;
}

const std::vector<int32> kNumPdfClasses = {0, 3, 3, 3, 3};

int32 MapEvent(const EventMap &map, const EventType &ev) {
  int32 pdf = -1;
  EXPECT_TRUE(map.Map(ev, &pdf)) << EventToString(ev);
  return pdf;
}

double CountOnPdf(const EventMap &map, const BuildTreeStats &stats, int32 pdf) {
  double n = 0;
  for (const auto &s : stats)
    if (MapEvent(map, s.first) == pdf) n += s.second.Count();
  return n;
}

TEST(BuildTree, FirstSplitIsPhone2sRightContext) {
  BuildTreeStats stats = SyntheticStats(20, 1);
  BuildTreeOptions opts;
  opts.max_leaves = 5;  // the 4 roots plus one split
  opts.thresh = 0;
  opts.cluster_thresh = 0;
  BuildTreeSummary summary;
  auto map = BuildTree(SyntheticQuestions(), SyntheticRoots(), kNumPdfClasses,
                       stats, opts, &summary);
  EXPECT_EQ(summary.num_leaves, 5);
  EXPECT_EQ(map->MaxResult(), 5);
  // Phone 2 before 3 or 4 has its own pdf; before 1, 2 or the end another.
  int32 yes = MapEvent(*map, {{kPdfClass, 1}, {0, 1}, {1, 2}, {2, 3}});
  EXPECT_EQ(MapEvent(*map, {{kPdfClass, 1}, {0, 4}, {1, 2}, {2, 4}}), yes);
  int32 no = MapEvent(*map, {{kPdfClass, 1}, {0, 1}, {1, 2}, {2, 1}});
  EXPECT_NE(yes, no);
  EXPECT_EQ(MapEvent(*map, {{kPdfClass, 1}, {0, 3}, {1, 2}, {2, 0}}), no);
  // The other phones were not split: one pdf whatever the context.
  EXPECT_EQ(MapEvent(*map, {{kPdfClass, 0}, {0, 1}, {1, 3}, {2, 4}}),
            MapEvent(*map, {{kPdfClass, 2}, {0, 4}, {1, 3}, {2, 1}}));

  // The gain equals the closed form 0.5 (n sum log var - n_y sum log var_y
  // - n_n sum log var_n), computed here from the pooled sums of phone 2's
  // events; relative tolerance 1e-9.
  GaussStats all, y;
  for (const auto &s : stats) {
    int32 c, r;
    EventValue(s.first, 1, &c);
    EventValue(s.first, 2, &r);
    if (c != 2) continue;
    all.Add(s.second);
    if (r == 3 || r == 4) y.Add(s.second);
  }
  GaussStats n(all);
  n.Sub(y);
  auto n_sum_log_var = [](const GaussStats &g) {
    double t = 0;
    for (int d = 0; d < g.Dim(); ++d) {
      double m = g.Sum()[d] / g.Count();
      t += std::log(std::max(g.SumSq()[d] / g.Count() - m * m, 0.01));
    }
    return g.Count() * t;
  };
  double want = 0.5 * (n_sum_log_var(all) - n_sum_log_var(y) - n_sum_log_var(n));
  EXPECT_GT(want, 100.0);
  EXPECT_NEAR(summary.split_gain, want, 1e-9 * want);
  ASSERT_EQ(summary.roots.size(), 4u);
  EXPECT_NEAR(summary.roots[1].gain, want, 1e-9 * want);
  EXPECT_EQ(summary.roots[0].gain, 0.0);
}

TEST(BuildTree, MaxLeavesIsHonoured) {
  BuildTreeStats stats = SyntheticStats(20, 2);
  for (int32 max_leaves : {4, 7, 12}) {
    BuildTreeOptions opts;
    opts.max_leaves = max_leaves;
    opts.thresh = 0;
    opts.cluster_thresh = 0;
    BuildTreeSummary summary;
    auto map = BuildTree(SyntheticQuestions(), SyntheticRoots(), kNumPdfClasses,
                         stats, opts, &summary);
    EXPECT_EQ(summary.num_leaves, max_leaves);
    EXPECT_EQ(map->MaxResult(), max_leaves);
  }
}

TEST(BuildTree, ThreshIsHonoured) {
  BuildTreeStats stats = SyntheticStats(20, 3);
  BuildTreeOptions opts;
  opts.max_leaves = 0;
  opts.cluster_thresh = 0;
  opts.thresh = 1e9;  // no split gains that much
  BuildTreeSummary summary;
  BuildTree(SyntheticQuestions(), SyntheticRoots(), kNumPdfClasses, stats, opts,
            &summary);
  EXPECT_EQ(summary.num_leaves, 4);
  // A threshold below the one real effect: that split and only splits
  // gaining more than the threshold are made; raising max-leaves changes
  // nothing (the threshold stopped it).
  opts.thresh = 50;
  BuildTree(SyntheticQuestions(), SyntheticRoots(), kNumPdfClasses, stats, opts,
            &summary);
  EXPECT_GE(summary.num_leaves, 5);
  EXPECT_GT(summary.smallest_split, 50);
  BuildTreeSummary more;
  opts.max_leaves = 1000;
  BuildTree(SyntheticQuestions(), SyntheticRoots(), kNumPdfClasses, stats, opts,
            &more);
  EXPECT_EQ(more.num_leaves, summary.num_leaves);
  EXPECT_EQ(more.split_gain, summary.split_gain);
}

TEST(BuildTree, MinCountIsHonoured) {
  BuildTreeStats stats = SyntheticStats(4, 4);
  BuildTreeOptions opts;
  opts.max_leaves = 60;
  opts.thresh = 0;
  opts.cluster_thresh = 0;
  BuildTreeSummary summary;
  auto loose = BuildTree(SyntheticQuestions(), SyntheticRoots(), kNumPdfClasses,
                         stats, opts, &summary);
  const double kMin = 100;
  double smallest_loose = 1e30;
  for (int32 pdf = 0; pdf < loose->MaxResult(); ++pdf)
    smallest_loose = std::min(smallest_loose, CountOnPdf(*loose, stats, pdf));
  ASSERT_LT(smallest_loose, kMin);  // without the option some leaf is smaller
  opts.min_count = kMin;
  auto tight = BuildTree(SyntheticQuestions(), SyntheticRoots(), kNumPdfClasses,
                         stats, opts, &summary);
  EXPECT_GT(tight->MaxResult(), 4);
  for (int32 pdf = 0; pdf < tight->MaxResult(); ++pdf)
    EXPECT_GE(CountOnPdf(*tight, stats, pdf), kMin) << "pdf " << pdf;
}

TEST(BuildTree, EveryTrainingEventMapsToALeafAndEveryLeafIsUsed) {
  BuildTreeStats stats = SyntheticStats(10, 5);
  BuildTreeOptions opts;
  opts.max_leaves = 30;
  opts.thresh = 10;
  BuildTreeSummary summary;
  auto map = BuildTree(SyntheticQuestions(), SyntheticRoots(), kNumPdfClasses,
                       stats, opts, &summary);
  std::vector<int32> used(map->MaxResult(), 0);
  for (const auto &s : stats) {
    int32 pdf = MapEvent(*map, s.first);
    ASSERT_GE(pdf, 0);
    ASSERT_LT(pdf, map->MaxResult());
    used[pdf] = 1;
  }
  for (int32 pdf = 0; pdf < map->MaxResult(); ++pdf) EXPECT_TRUE(used[pdf]) << pdf;
  // Merging never adds leaves, and costs likelihood.
  EXPECT_LE(summary.num_leaves, summary.num_leaves_split);
  EXPECT_LE(summary.cluster_change, 1e-9);
}

TEST(BuildTree, MergingWithinARootUndoesCheapSplits) {
  // With a merge threshold above every split, each root's leaves merge
  // back into one leaf per root (merging never crosses roots).
  BuildTreeStats stats = SyntheticStats(10, 6);
  BuildTreeOptions opts;
  opts.max_leaves = 20;
  opts.thresh = 0;
  opts.cluster_thresh = 1e12;
  BuildTreeSummary summary;
  auto map = BuildTree(SyntheticQuestions(), SyntheticRoots(), kNumPdfClasses,
                       stats, opts, &summary);
  EXPECT_EQ(summary.num_leaves_split, 20);
  EXPECT_EQ(summary.num_leaves, 4);
}

TEST(BuildTree, ContextIndependentPhonesAndSharedSets) {
  // Phone 5 is context independent (events have only keys -1 and 1) and
  // shares a root with phone 6; phones 1..4 as before.
  BuildTreeStats stats = SyntheticStats(10, 7);
  TreeStatsAccumulator acc;
  acc.Add(stats, "synthetic");
  for (int32 p = 5; p <= 6; ++p)
    for (int32 pc = 0; pc < 3; ++pc) {
      GaussStats &g = acc.StatsFor({{kPdfClass, pc}, {1, p}}, 2, 0.01f);
      for (int32 t = 0; t < 30; ++t) {
        float x[2] = {10.0f * pc + 0.1f * t, -1.0f + 0.05f * t};
        g.AddFrame(x, 1.0);
      }
    }
  acc.Get(&stats);
  std::vector<TreeRoot> roots = SyntheticRoots();
  TreeRoot sil;
  sil.phones = {5, 6};
  roots.push_back(sil);
  std::vector<int32> npc = {0, 3, 3, 3, 3, 3, 3};
  BuildTreeOptions opts;
  opts.max_leaves = 40;
  opts.thresh = 1;
  BuildTreeSummary summary;
  auto map = BuildTree(SyntheticQuestions(), roots, npc, stats, opts, &summary);
  // The shared root of 5 and 6 split on the pdf class only.
  int32 a = MapEvent(*map, {{kPdfClass, 0}, {1, 5}});
  EXPECT_EQ(MapEvent(*map, {{kPdfClass, 0}, {1, 6}}), a);
  EXPECT_NE(MapEvent(*map, {{kPdfClass, 2}, {1, 5}}), a);
}

TEST(BuildTree, RootsNamingAPhoneWithoutTopologyFail) {
  BuildTreeStats stats = SyntheticStats(2, 8);
  std::vector<TreeRoot> roots = SyntheticRoots();
  roots[3].phones = {7};
  BuildTreeOptions opts;
  BuildTreeSummary summary;
  try {
    BuildTree(SyntheticQuestions(), roots, kNumPdfClasses, stats, opts, &summary);
    FAIL() << "expected an error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("phone 7"), std::string::npos) << e.what();
  }
  // Stats of a phone that has no root: the error names the event.
  roots = SyntheticRoots();
  roots.pop_back();
  try {
    BuildTree(SyntheticQuestions(), roots, kNumPdfClasses, stats, opts, &summary);
    FAIL() << "expected an error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("map to no root"), std::string::npos) << e.what();
  }
}

TEST(Questions, CompileAndRoundTrip) {
  Questions q = SyntheticQuestions();
  EXPECT_EQ(q.Keys(), (std::vector<int32>{-1, 0, 1, 2}));
  EXPECT_EQ(q.QuestionsOf(kPdfClass),
            (std::vector<std::vector<int32>>{{0}, {0, 1}}));
  for (bool binary : {true, false}) {
    std::ostringstream os;
    q.Write(os, binary);
    std::istringstream is(os.str());
    Questions back;
    back.Read(is, binary);
    for (int32 k : q.Keys()) EXPECT_EQ(back.QuestionsOf(k), q.QuestionsOf(k));
  }
}

TEST(AutomaticallyObtainQuestions, SeparatesTwoDistinctGroups) {
  // Phones 1..3 near 0, phones 4..6 near 20 (pdf class 1); class 0 is
  // noise that must be ignored with --pdf-class-list=1.
  TreeStatsAccumulator acc;
  std::mt19937 rng(9);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  for (int32 p = 1; p <= 6; ++p)
    for (int32 pc = 0; pc < 2; ++pc) {
      GaussStats &g = acc.StatsFor({{kPdfClass, pc}, {0, 0}, {1, p}, {2, 0}}, 2, 0.01f);
      float mean = pc == 1 ? (p <= 3 ? 0.5f * p : 20.0f + 0.5f * p) : 100.0f * (p % 2);
      for (int32 t = 0; t < 50; ++t) {
        float x[2] = {mean + gauss(rng), mean + gauss(rng)};
        g.AddFrame(x, 1.0);
      }
    }
  BuildTreeStats stats;
  acc.Get(&stats);
  std::vector<std::vector<int32>> sets = {{1}, {2}, {3}, {4}, {5}, {6}}, qs;
  AutomaticallyObtainQuestions(stats, sets, {1}, 1, &qs);
  auto has = [&](const std::vector<int32> &q) {
    return std::find(qs.begin(), qs.end(), q) != qs.end();
  };
  EXPECT_TRUE(has({1, 2, 3}));
  EXPECT_TRUE(has({4, 5, 6}));
  EXPECT_TRUE(has({1, 2, 3, 4, 5, 6}));
  for (int32 p = 1; p <= 6; ++p) EXPECT_TRUE(has({p}));
  // A binary tree over 6 leaves has 11 nodes.
  EXPECT_EQ(qs.size(), 11u);
}

TEST(TwoWayKMeans, FindsTheObviousPartition) {
  std::vector<GaussStats> pts;
  for (float m : {0.0f, 0.3f, 9.0f, 0.1f, 9.5f}) {
    GaussStats g(1, 0.01f);
    for (float d : {-1.0f, 1.0f}) {
      float x = m + d;
      g.AddFrame(&x, 1.0);
    }
    pts.push_back(g);
  }
  std::vector<int32> a;
  double gain = TwoWayKMeans(pts, 10, 1, &a);
  EXPECT_GT(gain, 0.0);
  EXPECT_EQ(a[0], a[1]);
  EXPECT_EQ(a[0], a[3]);
  EXPECT_EQ(a[2], a[4]);
  EXPECT_NE(a[0], a[2]);
}

}  // namespace
}  // namespace lipkit
