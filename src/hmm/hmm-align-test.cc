// hmm/hmm-align-test.cc -- Viterbi and forward-backward against brute-force
// enumeration of every path on tiny graphs.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "hmm/hmm-align.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <random>

#include "hmm/training-graph.h"

namespace lipkit {
namespace {

TransitionModel MakeModel() {
  HmmTopology topo = MakeStandardTopology({1, 2, 3}, {4});
  std::vector<int32> num_classes(5, 0);
  for (int32 p = 1; p <= 4; ++p) num_classes[p] = topo.NumPdfClasses(p);
  return TransitionModel(
      MonophoneContextDependency({{1}, {2}, {3}, {4}}, num_classes), topo);
}

struct Path {
  std::vector<int32> tids;
  double score;
};

// Every complete path of exactly T frames.
void Enumerate(const AlignGraph &g, const MatrixF &ll, float ascale,
               std::vector<Path> *paths) {
  const int32 T = static_cast<int32>(ll.rows());
  std::vector<int32> tids;
  std::function<void(int32, int32, double)> visit = [&](int32 node, int32 t,
                                                        double score) {
    score += ascale * ll(t, g.node_col[node]);
    for (const AlignGraph::Arc &a : g.arcs[node]) {
      tids.push_back(a.tid);
      if (a.dest == AlignGraph::kFinal) {
        if (t + 1 == T) paths->push_back({tids, score + a.weight});
      } else if (t + 1 < T) {
        visit(a.dest, t + 1, score + a.weight);
      }
      tids.pop_back();
    }
  };
  for (const auto &s : g.start) visit(s.first, 0, s.second);
}

MatrixF RandomLoglikes(int32 T, int32 cols, int seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> d(0.0f, 2.0f);
  MatrixF m(T, cols);
  for (int32 t = 0; t < T; ++t)
    for (int32 j = 0; j < cols; ++j) m(t, j) = d(rng);
  return m;
}

AlignGraph SilenceWordGraph(const TransitionModel &tm) {
  // Word 10 = phone 1; word 11 = phone 2 or phones 3 1; optional silence 4.
  Lexicon lex;
  lex.AddPronunciation(10, {1});
  lex.AddPronunciation(11, {2});
  lex.AddPronunciation(11, {3, 1});
  TrainingGraphOptions opts;
  opts.optional_silence = 4;
  opts.sil_prob = 0.3f;
  AlignGraph g;
  std::string err;
  EXPECT_TRUE(BuildTrainingGraph(tm, lex, {10, 11}, opts, &g, &err)) << err;
  return g;
}

TEST(ViterbiAlign, EqualsBruteForceBestPath) {
  TransitionModel tm = MakeModel();
  for (int seed = 0; seed < 5; ++seed) {
    AlignGraph g;
    if (seed < 3) {
      TrainingGraphOptions opts;
      BuildLinearPhoneGraph(tm, {1, 2}, opts, &g);
    } else {
      g = SilenceWordGraph(tm);
    }
    int32 T = (seed < 3) ? 9 : 8;
    MatrixF ll = RandomLoglikes(T, static_cast<int32>(g.pdfs.size()), seed);
    std::vector<Path> paths;
    Enumerate(g, ll, 1.0f, &paths);
    ASSERT_GT(paths.size(), 10u);
    const Path *best = &paths[0];
    for (const Path &p : paths)
      if (p.score > best->score) best = &p;
    std::vector<int32> ali;
    double score;
    ASSERT_TRUE(ViterbiAlign(g, ll, 1.0f, 1000.0f, &ali, &score));
    EXPECT_NEAR(score, best->score, 1e-4) << "seed " << seed;
    EXPECT_EQ(ali, best->tids) << "seed " << seed << ", " << paths.size()
                               << " paths";
  }
}

TEST(ViterbiAlign, FailsWhenTooShortAndRetriesWithWiderBeam) {
  TransitionModel tm = MakeModel();
  AlignGraph g;
  BuildLinearPhoneGraph(tm, {1, 2}, TrainingGraphOptions(), &g);
  EXPECT_EQ(g.MinFrames(), 6);
  std::vector<int32> ali;
  double score;
  EXPECT_FALSE(ViterbiAlign(g, RandomLoglikes(5, 6, 1), 1.0f, 100.0f, &ali, &score));
  // Likelihoods that favour the wrong end early make a tiny beam prune the
  // only complete path; a wide retry beam recovers it.
  // Flat likelihoods: self-loops (0.75) beat forward transitions (0.25),
  // so a tiny beam keeps only the path that never leaves state 0.
  MatrixF ll = MatrixF::Zero(6, 6);
  EXPECT_FALSE(ViterbiAlign(g, ll, 1.0f, 1e-3f, &ali, &score));
  AlignConfig cfg;
  cfg.beam = 1e-3f;
  cfg.retry_beam = 100.0f;
  bool retried;
  EXPECT_TRUE(AlignWithRetry(g, ll, 1.0f, cfg, &ali, &score, &retried));
  EXPECT_TRUE(retried);
  EXPECT_EQ(ali.size(), 6u);
}

TEST(ForwardBackward, PosteriorsSumToOneAndMatchEnumeration) {
  TransitionModel tm = MakeModel();
  for (int seed = 0; seed < 4; ++seed) {
    AlignGraph g;
    if (seed % 2 == 0)
      BuildLinearPhoneGraph(tm, {2, 3}, TrainingGraphOptions(), &g);
    else
      g = SilenceWordGraph(tm);
    const int32 T = 8;
    const float ascale = 0.5f;
    MatrixF ll = RandomLoglikes(T, static_cast<int32>(g.pdfs.size()), 10 + seed);
    std::vector<Path> paths;
    Enumerate(g, ll, ascale, &paths);
    ASSERT_FALSE(paths.empty());
    double total = -std::numeric_limits<double>::infinity();
    for (const Path &p : paths) {
      double a = std::max(total, p.score), b = std::min(total, p.score);
      total = std::isinf(b) ? a : a + std::log1p(std::exp(b - a));
    }
    std::vector<std::map<int32, double>> want(T);
    for (const Path &p : paths)
      for (int32 t = 0; t < T; ++t) want[t][p.tids[t]] += std::exp(p.score - total);
    Posterior post;
    double fb_total = ForwardBackward(g, ll, ascale, &post);
    EXPECT_NEAR(fb_total, total, 1e-6) << "seed " << seed;
    ASSERT_EQ(post.size(), static_cast<size_t>(T));
    for (int32 t = 0; t < T; ++t) {
      double sum = 0.0;
      for (const auto &pr : post[t]) {
        sum += pr.second;
        EXPECT_NEAR(pr.second, want[t][pr.first], 1e-5)
            << "frame " << t << " tid " << pr.first;
      }
      EXPECT_NEAR(sum, 1.0, 1e-5) << "frame " << t;
      EXPECT_EQ(post[t].size(), want[t].size());
    }
  }
}

TEST(BuildTrainingGraph, UnknownWordFails) {
  TransitionModel tm = MakeModel();
  Lexicon lex;
  lex.AddPronunciation(10, {1});
  AlignGraph g;
  std::string err;
  EXPECT_FALSE(BuildTrainingGraph(tm, lex, {10, 12}, TrainingGraphOptions(), &g, &err));
  EXPECT_NE(err.find("12"), std::string::npos);
}

TEST(BuildTrainingGraph, OptionalSilenceWeights) {
  TransitionModel tm = MakeModel();
  AlignGraph g = SilenceWordGraph(tm);
  // Entry: silence (0.3) or word 10's phone directly (0.7).
  ASSERT_EQ(g.start.size(), 2u);
  double total = 0.0;
  for (const auto &s : g.start) total += std::exp(s.second);
  EXPECT_NEAR(total, 1.0, 1e-6);
  EXPECT_EQ(g.MinFrames(), 6);  // phone 1 then phone 2, no silence
}

TEST(EqualAlign, SpreadsFramesOverStates) {
  TransitionModel tm = MakeModel();
  Lexicon lex;
  lex.AddPronunciation(10, {1, 4});
  std::vector<int32> ali;
  std::string err;
  ASSERT_TRUE(EqualAlign(tm, lex, {10}, 16, &ali, &err)) << err;
  ASSERT_EQ(ali.size(), 16u);
  std::vector<std::vector<int32>> split;
  ASSERT_TRUE(SplitToPhones(tm, ali, &split));
  ASSERT_EQ(split.size(), 2u);
  // 8 states: phone 1 gets 3 * 16 / 8 = 6 frames.
  EXPECT_EQ(split[0].size(), 6u);
  EXPECT_EQ(tm.TransitionIdToPhone(split[1][0]), 4);
  EXPECT_FALSE(EqualAlign(tm, lex, {10}, 7, &ali, &err));
  EXPECT_NE(err.find("too short"), std::string::npos);
  EXPECT_FALSE(EqualAlign(tm, lex, {99}, 20, &ali, &err));
}

}  // namespace
}  // namespace lipkit
