// seq/phone-lm-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "seq/phone-lm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace lipkit {
namespace {

std::vector<std::vector<int32>> RandomSequences(uint32 seed, int32 n) {
  std::mt19937 rng(seed);
  std::vector<std::vector<int32>> seqs(n);
  for (auto &s : seqs) {
    const int32 len = 1 + rng() % 12;
    for (int32 i = 0; i < len; i++) s.push_back(1 + rng() % 6);
  }
  return seqs;
}

TEST(PhoneLm, EveryDistributionSumsToOne) {
  const auto seqs = RandomSequences(3, 40);
  for (int32 order = 1; order <= 4; order++) {
    PhoneLmOptions opts;
    opts.order = order;
    PhoneLm lm;
    lm.Estimate(seqs, opts);
    for (int32 s = 0; s < lm.NumStates(); s++) {
      double sum = std::exp(lm.LogProb(s, PhoneLm::kEos));
      for (int32 p : lm.Phones()) sum += std::exp(lm.LogProb(s, p));
      EXPECT_NEAR(sum, 1.0, 1e-12) << "order " << order << " state " << s;
    }
  }
}

TEST(PhoneLm, BigramMatchesHandComputedValues) {
  // Sequences "1 2" and "1 1": after <s>, c(1) = 2 (one distinct word);
  // unigram counts over tokens: 1:3, 2:1, </s>:2 of 6, 3 distinct.
  PhoneLmOptions opts;
  opts.order = 2;
  opts.discount = 0.5;
  PhoneLm lm;
  lm.Estimate({{1, 2}, {1, 1}}, opts);
  const double v = 3.0;  // vocabulary: 1, 2, </s>
  const double uni1 = (3 - 0.5) / 6 + 0.5 * 3 / 6 / v;
  const double uni2 = (1 - 0.5) / 6 + 0.5 * 3 / 6 / v;
  const int32 s0 = lm.StartState();
  EXPECT_EQ(lm.History(s0), std::vector<int32>({0}));
  EXPECT_NEAR(std::exp(lm.LogProb(s0, 1)), (2 - 0.5) / 2 + 0.5 * 1 / 2 * uni1,
              1e-12);
  EXPECT_NEAR(std::exp(lm.LogProb(s0, 2)), 0.5 * 1 / 2 * uni2, 1e-12);
  // After phone 1: followed by 2, 1 and </s> once each.
  const int32 s1 = lm.NextState(s0, 1);
  EXPECT_EQ(lm.History(s1), std::vector<int32>({1}));
  EXPECT_NEAR(std::exp(lm.LogProb(s1, 2)), 0.5 / 3 + 0.5 * 3 / 3 * uni2, 1e-12);
  // A phone-2 history was seen (followed by </s>).
  EXPECT_EQ(lm.History(lm.NextState(s1, 2)), std::vector<int32>({2}));
}

TEST(PhoneLm, UnseenHistoryBacksOffToItsSuffix) {
  PhoneLmOptions opts;
  opts.order = 3;
  PhoneLm lm;
  lm.Estimate({{1, 2, 3}, {3, 1}}, opts);
  // "2 1" never occurred: the state after 1 in history (.. 2) is (1) alone.
  const int32 s = lm.NextState(lm.NextState(lm.StartState(), 1), 2);
  EXPECT_EQ(lm.History(s), std::vector<int32>({1, 2}));
  const int32 t = lm.NextState(s, 1);
  EXPECT_EQ(lm.History(t), std::vector<int32>({1}));
}

TEST(PhoneLm, HigherOrderFitsTrainingDataBetter) {
  const auto seqs = RandomSequences(5, 60);
  double prev = 1e30;
  for (int32 order = 1; order <= 3; order++) {
    PhoneLmOptions opts;
    opts.order = order;
    PhoneLm lm;
    lm.Estimate(seqs, opts);
    const double ppl = lm.Perplexity(seqs);
    EXPECT_LT(ppl, prev) << "order " << order;
    EXPECT_GT(ppl, 1.0);
    prev = ppl;
  }
}

TEST(PhoneLm, RejectsBadInput) {
  PhoneLm lm;
  PhoneLmOptions opts;
  EXPECT_THROW(lm.Estimate({{1, 0}}, opts), std::exception);
  EXPECT_THROW(lm.Estimate({{}}, opts), std::exception);
  opts.order = 0;
  EXPECT_THROW(lm.Estimate({{1}}, opts), std::exception);
}

}  // namespace
}  // namespace lipkit
