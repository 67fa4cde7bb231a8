// nnet/nnet-shuffle-buffer-test.cc -- every frame comes out once with its
// targets, whether they are posteriors (cross-entropy) or float columns
// beside the inputs (regression), and the shuffle depends on the seed only.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "nnet/nnet-shuffle-buffer.h"

#include <gtest/gtest.h>

#include <set>
#include <vector>

namespace lipkit {
namespace {

TEST(FrameShuffleBuffer, KeepsEveryFrameOnceWithItsPosteriors) {
  FrameShuffleBuffer buf(10, 1, true, 3);
  MatrixF f(7, 1);
  Posterior p(7);
  for (int32 i = 0; i < 7; i++) {
    f(i, 0) = i;
    p[i] = {{100 + i, 1.0f}};
  }
  p[2].push_back({5, 0.5f});  // one wider frame widens them all
  buf.Add(f, &p, 7);
  buf.Add(f * 1.0f + MatrixF::Constant(7, 1, 7.0f), &p, 5);  // 7..11
  buf.Shuffle();
  std::set<int32> seen;
  MatrixF out;
  FrameTargets t;
  while (buf.NumFrames() > 0) {
    buf.Take(5, &out, &t);
    ASSERT_EQ(t.ids.cols(), 2);
    for (int32 r = 0; r < out.rows(); r++) {
      int32 v = static_cast<int32>(out(r, 0));
      EXPECT_TRUE(seen.insert(v).second);
      EXPECT_EQ(t.ids(r, 0), 100 + (v % 7));
      EXPECT_EQ(t.ids(r, 1), v % 7 == 2 ? 5 : -1);
      EXPECT_EQ(t.weights(r, 1), v % 7 == 2 ? 0.5f : 0.0f);
    }
  }
  EXPECT_EQ(seen.size(), 12u);
}

TEST(FrameShuffleBuffer, KeepsInputsAndTargetColumnsTogether) {
  FrameShuffleBuffer buf(100, 3, false, 3);
  MatrixF x(30, 2), t(30, 1);
  for (int32 i = 0; i < 30; i++) {
    x(i, 0) = i;
    x(i, 1) = -i;
    t(i, 0) = 2 * i;
  }
  buf.Add(x.topRows(10), t.topRows(10));
  MatrixF bx, bt;
  buf.Take(4, 2, &bx, &bt);  // frames 0..3, in order (no shuffle yet)
  EXPECT_EQ(bx(3, 0), 3);
  buf.Add(x.bottomRows(20), t.bottomRows(20));  // after the 6 left
  buf.Shuffle();
  std::set<int32> seen;
  bool moved = false;
  int32 pos = 4;
  while (buf.NumFrames() > 0) {
    buf.Take(7, 2, &bx, &bt);
    for (int32 r = 0; r < bx.rows(); r++, pos++) {
      EXPECT_EQ(bx(r, 1), -bx(r, 0));
      EXPECT_EQ(bt(r, 0), 2 * bx(r, 0));
      seen.insert(static_cast<int32>(bx(r, 0)));
      if (bx(r, 0) != pos) moved = true;
    }
  }
  EXPECT_EQ(seen.size(), 26u);
  EXPECT_EQ(*seen.begin(), 4);
  EXPECT_TRUE(moved);
}

TEST(FrameShuffleBuffer, OrderDependsOnTheSeedOnly) {
  auto order = [](uint32 seed) {
    FrameShuffleBuffer buf(64, 1, false, seed);
    MatrixF x(50, 1), none(50, 0);
    for (int32 i = 0; i < 50; i++) x(i, 0) = i;
    buf.Add(x, none);
    buf.Shuffle();
    MatrixF a, b;
    buf.Take(50, 1, &a, &b);
    return std::vector<float>(a.data(), a.data() + a.size());
  };
  EXPECT_EQ(order(7), order(7));
  EXPECT_NE(order(7), order(8));
}

}  // namespace
}  // namespace lipkit
