// hmm/tree-accu-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "hmm/tree-accu.h"

#include <gtest/gtest.h>

#include "base/log.h"

namespace lipkit {
namespace {

TEST(MakeTreeEvent, WindowWithEdgesAndContextIndependentPhones) {
  std::vector<int32> phones = {4, 5, 6};
  EXPECT_EQ(MakeTreeEvent(phones, 0, 2, 3, 1, {}),
            (EventType{{-1, 2}, {0, 0}, {1, 4}, {2, 5}}));
  EXPECT_EQ(MakeTreeEvent(phones, 2, 0, 3, 1, {}),
            (EventType{{-1, 0}, {0, 5}, {1, 6}, {2, 0}}));
  EXPECT_EQ(MakeTreeEvent(phones, 1, 1, 3, 1, {5}), (EventType{{-1, 1}, {1, 5}}));
  // Width 2, central position 1 (left biphone).
  EXPECT_EQ(MakeTreeEvent(phones, 1, 0, 2, 1, {}),
            (EventType{{-1, 0}, {0, 4}, {1, 5}}));
}

TEST(AccumulateTreeStats, CountsEveryFrameUnderItsEvent) {
  HmmTopology topo = MakeStandardTopology({1, 2, 3}, {});
  std::vector<int32> npc = {0, 3, 3, 3};
  ContextDependency ctx = MonophoneContextDependency({{1}, {2}, {3}}, npc);
  TransitionModel tm(ctx, topo);
  // Phones 1 2 3, each state left after one frame, plus one self-loop in
  // phone 2's first state: 10 frames.
  std::vector<int32> ali;
  for (int32 p = 1; p <= 3; ++p)
    for (int32 s = 0; s < 3; ++s) {
      int32 pdf;
      ASSERT_TRUE(ctx.Compute({p}, s, &pdf));
      int32 ts = tm.TupleToTransitionState(p, s, pdf);
      if (p == 2 && s == 0) ali.push_back(tm.PairToTransitionId(ts, 0));
      ali.push_back(tm.PairToTransitionId(ts, 1));
    }
  ASSERT_EQ(ali.size(), 10u);
  MatrixF feats(10, 1);
  for (int32 t = 0; t < 10; ++t) feats(t, 0) = static_cast<float>(t);
  AccumulateTreeStatsOptions opts;
  TreeStatsAccumulator acc;
  std::string error;
  ASSERT_TRUE(AccumulateTreeStats(tm, opts, {3}, ali, feats, &acc, &error)) << error;
  BuildTreeStats stats;
  acc.Get(&stats);
  EXPECT_EQ(stats.size(), 9u);
  double total = 0;
  for (const auto &s : stats) {
    total += s.second.Count();
    if (s.first == EventType{{-1, 0}, {0, 1}, {1, 2}, {2, 3}}) {
      EXPECT_EQ(s.second.Count(), 2.0);     // frames 3 and 4
      EXPECT_EQ(s.second.Sum()[0], 7.0);
      EXPECT_EQ(s.second.SumSq()[0], 25.0);
    }
    int32 c;
    ASSERT_TRUE(EventValue(s.first, 1, &c));
    if (c == 3) {
      EXPECT_EQ(s.first.size(), 2u);  // context independent
    }
  }
  EXPECT_EQ(total, 10.0);
  // A cut-off alignment does not split into phones.
  ali.pop_back();
  feats.conservativeResize(9, 1);
  EXPECT_FALSE(AccumulateTreeStats(tm, opts, {3}, ali, feats, &acc, &error));
}

}  // namespace
}  // namespace lipkit
