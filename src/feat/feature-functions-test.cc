// feat/feature-functions-test.cc -- deltas, splicing, CMVN and the matrix
// operations against Kaldi's archives (tests/data/kaldi), within 1e-4.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/feature-functions.h"

#include <gtest/gtest.h>

#include "matrix/table-types.h"

namespace lipkit {
namespace {

const std::string kKaldi = "ark:tests/data/kaldi/";

template <class Fn>
void ForEachUtt(const std::string &in_ark, const std::string &ref_ark, Fn fn,
                double tol = 1e-4) {
  SequentialBaseFloatMatrixReader in(kKaldi + in_ark);
  RandomAccessBaseFloatMatrixReader ref(kKaldi + ref_ark);
  int n = 0;
  for (; !in.Done(); in.Next(), n++) {
    ASSERT_TRUE(ref.HasKey(in.Key())) << in.Key();
    MatrixF out;
    fn(in.Value(), &out);
    const MatrixF &want = ref.Value(in.Key());
    ASSERT_EQ(want.rows(), out.rows()) << in.Key();
    ASSERT_EQ(want.cols(), out.cols()) << in.Key();
    if (want.size() > 0) {
      EXPECT_LE((want - out).cwiseAbs().maxCoeff(), tol) << in.Key();
    }
  }
  EXPECT_GT(n, 0);
}

TEST(ComputeDeltas, MatchesKaldiAddDeltas) {
  DeltaFeaturesOptions opts;
  ForEachUtt("mfcc13.ark", "mfcc13_deltas.ark",
             [&](const MatrixF &in, MatrixF *out) { ComputeDeltas(opts, in, out); });
}

TEST(DeltaScales, AreKaldisFilters) {
  DeltaFeaturesOptions opts;  // order 2, window 2
  std::vector<std::vector<float>> s = DeltaScales(opts);
  ASSERT_EQ(s.size(), 3u);
  ASSERT_EQ(s[1].size(), 5u);
  ASSERT_EQ(s[2].size(), 9u);
  const float d1[5] = {-0.2f, -0.1f, 0.0f, 0.1f, 0.2f};
  for (int i = 0; i < 5; i++) EXPECT_NEAR(s[1][i], d1[i], 1e-7);
  // The second-order filter is the first convolved with itself.
  for (int i = 0; i < 9; i++) {
    double c = 0;
    for (int j = 0; j < 5; j++)
      if (i - j >= 0 && i - j < 5) c += d1[j] * d1[i - j];
    EXPECT_NEAR(s[2][i], c, 1e-7) << i;
  }
}

TEST(SpliceFrames, MatchesKaldiSpliceFeats) {
  // Kaldi's reference spliced the 40-dim filterbanks of two utterances.
  SequentialBaseFloatMatrixReader ref(kKaldi + "fbank40_splice10_2utts.ark");
  RandomAccessBaseFloatMatrixReader fb(kKaldi + "fbank40_hamming_10ms.ark");
  int n = 0;
  for (; !ref.Done(); ref.Next(), n++) {
    MatrixF out;
    SpliceFrames(fb.Value(ref.Key()), 10, 10, &out);
    ASSERT_EQ(out.rows(), ref.Value().rows());
    ASSERT_EQ(out.cols(), 840);
    EXPECT_EQ((out - ref.Value()).cwiseAbs().maxCoeff(), 0.0f) << ref.Key();
  }
  EXPECT_EQ(n, 2);
}

TEST(AccCmvnStats, MatchesKaldiComputeCmvnStats) {
  SequentialBaseFloatMatrixReader in(kKaldi + "mfcc13.ark");
  RandomAccessDoubleMatrixReader ref(kKaldi + "cmvn_stats_mfcc13.ark");
  for (; !in.Done(); in.Next()) {
    MatrixD stats = MatrixD::Zero(2, 14);
    AccCmvnStats(in.Value(), &stats);
    const MatrixD &want = ref.Value(in.Key());
    ASSERT_EQ(want.rows(), 2);
    ASSERT_EQ(want.cols(), 14);
    // Sums of squares reach 1e6: compare relative to their size.
    for (int r = 0; r < 2; r++)
      for (int c = 0; c < 14; c++)
        EXPECT_NEAR(stats(r, c), want(r, c), 1e-9 * std::abs(want(r, c)) + 1e-9)
            << in.Key() << " (" << r << "," << c << ")";
  }
}

TEST(ApplyCmvn, MatchesKaldiApplyCmvn) {
  RandomAccessDoubleMatrixReader stats(kKaldi + "cmvn_stats_mfcc13.ark");
  SequentialBaseFloatMatrixReader in(kKaldi + "mfcc13.ark");
  RandomAccessBaseFloatMatrixReader ref(kKaldi + "mfcc13_cmvn.ark");
  for (; !in.Done(); in.Next()) {
    MatrixF x = in.Value();
    ApplyCmvn(stats.Value(in.Key()), false, &x);
    EXPECT_LE((x - ref.Value(in.Key())).cwiseAbs().maxCoeff(), 1e-4) << in.Key();
  }
}

TEST(ApplyCmvn, VarianceNormalisationGivesUnitVariance) {
  MatrixF x(100, 3);
  for (int t = 0; t < 100; t++)
    for (int d = 0; d < 3; d++) x(t, d) = 5.0f * d + std::sin(0.3f * t * (d + 1)) * (d + 1);
  MatrixD stats = MatrixD::Zero(2, 4);
  AccCmvnStats(x, &stats);
  ApplyCmvn(stats, true, &x);
  for (int d = 0; d < 3; d++) {
    EXPECT_NEAR(x.col(d).cast<double>().mean(), 0.0, 1e-5);
    EXPECT_NEAR(x.col(d).cast<double>().squaredNorm() / 100.0, 1.0, 1e-4);
  }
  MatrixD bad = MatrixD::Zero(2, 4);
  EXPECT_THROW(ApplyCmvn(bad, false, &x), Error);       // count 0
  MatrixD wrong = MatrixD::Zero(2, 5);
  wrong(0, 4) = 10;
  EXPECT_THROW(ApplyCmvn(wrong, false, &x), Error);     // dimension
}

TEST(SubsampleFeats, MatchesKaldiSubsampleFeats) {
  ForEachUtt("fbank40_hamming_10ms.ark", "fbank40_subsample3.ark",
             [](const MatrixF &in, MatrixF *out) { SubsampleFeats(in, 3, 0, out); }, 0.0);
}

TEST(SubsampleFeats, NegativeNRepeatsFrames) {
  MatrixF x(2, 1);
  x << 1, 2;
  MatrixF y;
  SubsampleFeats(x, -3, 0, &y);
  ASSERT_EQ(y.rows(), 6);
  EXPECT_EQ(y(2, 0), 1);
  EXPECT_EQ(y(3, 0), 2);
  SubsampleFeats(x, 2, 1, &y);
  ASSERT_EQ(y.rows(), 1);
  EXPECT_EQ(y(0, 0), 2);
}

TEST(ParseColumnList, RangesAndErrors) {
  EXPECT_EQ(ParseColumnList("0-2,5"), (std::vector<int32>{0, 1, 2, 5}));
  EXPECT_EQ(ParseColumnList("7"), (std::vector<int32>{7}));
  EXPECT_THROW(ParseColumnList("3-1"), Error);
  EXPECT_THROW(ParseColumnList("a"), Error);
  EXPECT_THROW(ParseColumnList(""), Error);
  MatrixF x = MatrixF::Zero(2, 3), y;
  EXPECT_THROW(SelectColumns(x, {0, 3}, &y), Error);
}

TEST(PasteFeats, TruncatesWithinTolerance) {
  MatrixF a = MatrixF::Ones(5, 2), b = MatrixF::Constant(4, 3, 2.0f), y;
  EXPECT_THROW(PasteFeats({&a, &b}, 0, &y), Error);
  PasteFeats({&a, &b}, 1, &y);
  ASSERT_EQ(y.rows(), 4);
  ASSERT_EQ(y.cols(), 5);
  EXPECT_EQ(y(3, 1), 1.0f);
  EXPECT_EQ(y(3, 2), 2.0f);
}

TEST(TransformFeats, LinearAndAffine) {
  MatrixF x(2, 2), lin(3, 2), aff(3, 3), y;
  x << 1, 2, 3, 4;
  lin << 1, 0, 0, 1, 1, 1;
  TransformFeats(lin, x, &y);
  ASSERT_EQ(y.cols(), 3);
  EXPECT_EQ(y(1, 2), 7.0f);
  aff << 1, 0, 10, 0, 1, 20, 1, 1, 30;
  TransformFeats(aff, x, &y);
  EXPECT_EQ(y(0, 0), 11.0f);
  EXPECT_EQ(y(1, 2), 37.0f);
  MatrixF bad(3, 4);
  EXPECT_THROW(TransformFeats(bad, x, &y), Error);
}

}  // namespace
}  // namespace lipkit
