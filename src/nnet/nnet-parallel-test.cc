// nnet/nnet-parallel-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "nnet/nnet-parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "base/log.h"
#include "nnet/nnet-math.h"

namespace lipkit {
namespace {

TEST(TeamChunk, CoversTheRangeOnceInAlignedChunks) {
  for (int64 n : {0, 1, 63, 64, 65, 1000, 1024, 8000}) {
    for (int32 parts : {1, 2, 3, 7}) {
      int64 next = 0;
      for (int32 p = 0; p < parts; p++) {
        int64 b, e;
        TeamChunk(n, 64, p, parts, &b, &e);
        EXPECT_EQ(b, next) << n << " " << parts << " " << p;
        EXPECT_LE(b, e);
        if (e < n) {
          EXPECT_EQ(e % 64, 0) << n << " " << parts << " " << p;
        }
        next = e;
      }
      EXPECT_EQ(next, n);
    }
  }
}

TEST(ParallelFor, EveryIndexOnceOnEveryTeamSize) {
  for (int32 team : {1, 2, 3, 1}) {
    SetTeamSize(team);
    EXPECT_EQ(TeamSize(), team);
    std::vector<std::atomic<int>> hits(100000);
    for (int rep = 0; rep < 50; rep++)
      ParallelFor(hits.size(), 16, 1000, [&](int64 b, int64 e) {
        for (int64 i = b; i < e; i++) hits[i]++;
      });
    for (const auto &h : hits) ASSERT_EQ(h.load(), 50);
  }
}

TEST(ParallelFor, NestedCallsRunInline) {
  SetTeamSize(2);
  std::atomic<int64> total(0);
  ParallelFor(1 << 16, 1, 1 << 10, [&](int64 b, int64 e) {
    ParallelFor(e - b, 1, 1, [&](int64 b2, int64 e2) { total += e2 - b2; });
  });
  EXPECT_EQ(total.load(), 1 << 16);
  SetTeamSize(1);
}

TEST(ParallelFor, ExceptionReachesTheCaller) {
  SetTeamSize(2);
  EXPECT_THROW(ParallelFor(1 << 20, 1, 1 << 10,
                           [&](int64 b, int64) {
                             if (b > 0) throw std::runtime_error("worker");
                           }),
               std::runtime_error);
  // The team still works afterwards.
  std::atomic<int64> total(0);
  ParallelFor(1 << 20, 1, 1 << 10, [&](int64 b, int64 e) { total += e - b; });
  EXPECT_EQ(total.load(), 1 << 20);
  SetTeamSize(1);
}

// A product split over the team agrees with the single-threaded product.
// Not bitwise: the split moves elements between OpenBLAS's full-tile and
// edge kernels, which round the multiply-adds differently (measured: up to
// 8e-5 at k = 1024, a few units in the last place of sums of size ~30).
TEST(Gemm, TeamSplitMatchesOneThread) {
  GaussRandom rng(5);
  auto fill = [&](MatrixF *m, int r, int c) {
    m->resize(r, c);
    for (int i = 0; i < r; i++)
      for (int j = 0; j < c; j++) (*m)(i, j) = static_cast<float>(rng.Next());
  };
  struct Shape { int m, n, k; bool ta, tb; float beta; };
  for (const Shape &s : {Shape{256, 1024, 1024, false, true, 0.0f},
                         Shape{256, 4224, 1024, false, false, 0.0f},
                         Shape{1024, 1024, 256, true, false, 0.9f},
                         Shape{8000 / 4, 512, 256, true, false, 0.9f},
                         Shape{300, 130, 1100, false, true, 1.0f}}) {
    MatrixF a, b, c0, ref, par;
    if (s.ta) fill(&a, s.k, s.m); else fill(&a, s.m, s.k);
    if (s.tb) fill(&b, s.n, s.k); else fill(&b, s.k, s.n);
    fill(&c0, s.m, s.n);
    SetBlasThreads(1);
    ref = c0;
    AddMatMat<float>(1.0f, a, s.ta, b, s.tb, s.beta, &ref);
    SetBlasThreads(2);
    par = c0;
    AddMatMat<float>(1.0f, a, s.ta, b, s.tb, s.beta, &par);
    SetBlasThreads(1);
    // Tolerance: 1e-5 of the elements' typical magnitude, sqrt(k).
    const float tol = 1e-5f * std::sqrt(static_cast<float>(s.k));
    EXPECT_LE((ref - par).cwiseAbs().maxCoeff(), tol)
        << s.m << "x" << s.n << "x" << s.k;
  }
}

}  // namespace
}  // namespace lipkit
