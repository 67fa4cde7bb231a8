// gmm/gmm-train-test.cc -- forced alignment with a triphone tree recovers
// the true alignment of features drawn from known triphone Gaussians.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "gmm/gmm-train.h"

#include <gtest/gtest.h>

#include <random>

#include "hmm/triphone-test-utils.h"

namespace lipkit {
namespace {

// The transition-id of ts that goes to hmm-state `dest`.
int32 TidTo(const TransitionModel &tm, int32 ts, int32 dest) {
  for (int32 i = 0; i < tm.NumTransitionIndices(ts); ++i) {
    int32 tid = tm.PairToTransitionId(ts, i);
    if (tm.TransitionIdToDestState(tid) == dest) return tid;
  }
  return 0;
}

TEST(AlignUtterance, TriphoneAlignmentOfSyntheticFeaturesIsRecovered) {
  HmmTopology topo = MakeTriphoneTestTopo();
  ContextDependency tree = MakeTriphoneTestTree();
  TransitionModel tm(tree, topo);
  const int32 num_pdfs = tree.NumPdfs(), dim = num_pdfs;
  // One unit-variance Gaussian per pdf, mean 8 along its own axis: any two
  // pdfs are 11.3 standard deviations apart, so a frame lies nearer a
  // wrong mean with probability 8e-9 (Phi(-5.66)), and the true alignment
  // is the only plausible answer.
  std::normal_distribution<double> gauss(0.0, 1.0);
  AmDiagGmm am;
  am.Init(num_pdfs, VectorD::Zero(dim), VectorD::Ones(dim));
  MatrixD means = 8.0 * MatrixD::Identity(num_pdfs, dim);
  for (int32 p = 0; p < num_pdfs; ++p)
    am.GetPdf(p).SetParams(VectorD::Ones(1), means.row(p), MatrixD::Ones(1, dim));
  // Words 10: 1 | 3 2; 11: 2 | 3 1; 12: 1 2 3.
  Lexicon lex;
  lex.AddPronunciation(10, {1});
  lex.AddPronunciation(10, {3, 2});
  lex.AddPronunciation(11, {2});
  lex.AddPronunciation(11, {3, 1});
  lex.AddPronunciation(12, {1, 2, 3});
  TrainingGraphOptions opts;
  opts.optional_silence = 4;
  AlignConfig cfg;
  int64 frames = 0, utts = 0;
  for (int seed = 0; seed < 20; ++seed) {
    std::mt19937 r(100 + seed);
    // A transcript, a pronunciation per word and the optional silences.
    std::vector<int32> words, phones;
    int32 num_words = 1 + static_cast<int32>(r() % 4);
    for (int32 w = 0; w < num_words; ++w) words.push_back(10 + static_cast<int32>(r() % 3));
    for (size_t w = 0; w <= words.size(); ++w) {
      if (r() % 2) phones.push_back(4);
      if (w == words.size()) break;
      const auto &prons = *lex.Pronunciations(words[w]);
      const auto &pron = prons[r() % prons.size()];
      phones.insert(phones.end(), pron.begin(), pron.end());
    }
    // The true alignment: each state 1..5 frames (silence through states
    // 0 1 2 3 4), pdfs from the tree in context.
    std::vector<int32> truth;
    for (size_t i = 0; i < phones.size(); ++i) {
      int32 phone = phones[i];
      int32 left = i ? phones[i - 1] : 0;
      int32 right = i + 1 < phones.size() ? phones[i + 1] : 0;
      const auto &entry = topo.TopologyForPhone(phone);
      int32 n = static_cast<int32>(entry.size()) - 1;
      for (int32 s = 0; s < n; ++s) {
        int32 pdf;
        ASSERT_TRUE(tree.Compute({left, phone, right}, entry[s].pdf_class, &pdf));
        int32 ts = tm.TupleToTransitionState(phone, s, pdf);
        ASSERT_GT(ts, 0);
        int32 len = 1 + static_cast<int32>(r() % 5);
        for (int32 t = 1; t < len; ++t) truth.push_back(tm.SelfLoopOf(ts));
        truth.push_back(TidTo(tm, ts, s + 1));
      }
    }
    MatrixF feats(truth.size(), dim);
    for (size_t t = 0; t < truth.size(); ++t)
      for (int32 i = 0; i < dim; ++i)
        feats(t, i) = static_cast<float>(means(tm.TransitionIdToPdf(truth[t]), i) + gauss(r));
    std::vector<int32> ali;
    double score;
    bool retried;
    std::string msg;
    ASSERT_EQ(AlignUtterance(tm, tree, am, lex, opts, cfg, 1.0f, feats, words,
                             &ali, &score, &retried, &msg),
              AlignStatus::kOk)
        << msg;
    // Tolerance: none (see above); every frame's transition-id is the
    // true one.
    EXPECT_EQ(ali, truth) << "seed " << seed;
    frames += truth.size();
    ++utts;
  }
  EXPECT_GT(frames, 1000);
}

}  // namespace
}  // namespace lipkit
