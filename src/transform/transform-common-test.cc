// transform/transform-common-test.cc -- composing transforms against explicit
// products, transforming model means, grouping aligned frames.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include "transform/transform-common.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "base/log.h"

namespace lipkit {
namespace {

MatrixF Random(int32 r, int32 c, std::mt19937 *rng) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  MatrixF m(r, c);
  for (int32 i = 0; i < r; ++i)
    for (int32 j = 0; j < c; ++j) m(i, j) = g(*rng);
  return m;
}

// Applies a linear (D' x D) or affine (D' x (D + 1)) transform to x.
VectorD Apply(const MatrixF &t, const VectorD &x) {
  if (t.cols() == x.size()) return t.cast<double>() * x;
  return t.leftCols(x.size()).cast<double>() * x +
         t.col(x.size()).cast<double>();
}

// Tolerance: float matrices, products of a few terms of order 1: 1e-5.
TEST(ComposeTransforms, LinearTimesLinearIsTheProduct) {
  std::mt19937 rng(1);
  MatrixF a = Random(3, 4, &rng), b = Random(4, 5, &rng), c;
  ComposeTransforms(a, b, false, &c);
  ASSERT_EQ(c.rows(), 3);
  ASSERT_EQ(c.cols(), 5);
  EXPECT_LT((c - a * b).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(ComposeTransforms, LinearAAffineBIsAB) {
  // a linear with as many columns as b has rows: the plain product, so b's
  // offset is transformed by a too.
  std::mt19937 rng(2);
  MatrixF a = Random(3, 3, &rng), b = Random(3, 4, &rng), c;
  ComposeTransforms(a, b, true, &c);
  ASSERT_EQ(c.cols(), 4);
  VectorD x = Random(3, 1, &rng).cast<double>().col(0);
  EXPECT_LT((Apply(c, x) - Apply(a, Apply(b, x))).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(ComposeTransforms, AffineAAndLinearB) {
  std::mt19937 rng(3);
  MatrixF a = Random(3, 5, &rng), b = Random(4, 6, &rng), c;
  ComposeTransforms(a, b, false, &c);
  ASSERT_EQ(c.rows(), 3);
  ASSERT_EQ(c.cols(), 7);  // affine in b's input
  VectorD x = Random(6, 1, &rng).cast<double>().col(0);
  EXPECT_LT((Apply(c, x) - Apply(a, Apply(b, x))).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(ComposeTransforms, AffineAAndAffineB) {
  std::mt19937 rng(4);
  MatrixF a = Random(4, 5, &rng), b = Random(4, 5, &rng), c;
  ComposeTransforms(a, b, true, &c);
  ASSERT_EQ(c.rows(), 4);
  ASSERT_EQ(c.cols(), 5);
  VectorD x = Random(4, 1, &rng).cast<double>().col(0);
  EXPECT_LT((Apply(c, x) - Apply(a, Apply(b, x))).cwiseAbs().maxCoeff(), 1e-5);
  // The explicit product with b extended by [0 0 0 0 1].
  MatrixF b_ext = MatrixF::Zero(5, 5);
  b_ext.topRows(4) = b;
  b_ext(4, 4) = 1.0f;
  EXPECT_LT((c - a * b_ext).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(ComposeTransforms, MismatchedShapesThrow) {
  std::mt19937 rng(5);
  MatrixF a = Random(3, 7, &rng), b = Random(4, 4, &rng), c;
  EXPECT_THROW(ComposeTransforms(a, b, false, &c), Error);
  EXPECT_THROW(ComposeTransforms(a, MatrixF(), false, &c), Error);
}

TEST(TransformAmMeans, AppliesLinearAndAffineTransforms) {
  std::mt19937 rng(6);
  const int32 dim = 3;
  AmDiagGmm am;
  am.Init(2, VectorD::Constant(dim, 1.0), VectorD::Constant(dim, 2.0));
  MatrixD means = Random(1, dim, &rng).cast<double>();
  am.GetPdf(1).SetParams(VectorD::Ones(1), means,
                         MatrixD::Constant(1, dim, 0.5));
  MatrixF t = Random(dim, dim + 1, &rng);
  TransformAmMeans(t, &am);
  MatrixD got, vars;
  am.GetPdf(1).GetMeans(&got);
  am.GetPdf(1).GetVars(&vars);
  EXPECT_LT((got.row(0).transpose() -
             Apply(t, means.row(0).transpose())).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT((vars.array() - 0.5).abs().maxCoeff(), 1e-6);
  // A transform for another dimension is refused.
  EXPECT_THROW(TransformAmMeans(Random(dim, dim + 2, &rng), &am), Error);
  EXPECT_THROW(TransformAmMeans(Random(dim + 1, dim, &rng), &am), Error);
}

TEST(SilenceWeightOptions, ParsesAndValidates) {
  SilenceWeightOptions opts;
  EXPECT_TRUE(opts.PhoneSet().empty());
  opts.silence_phones = "1:2:5";
  EXPECT_EQ(opts.PhoneSet(), (std::set<int32>{1, 2, 5}));
  opts.silence_phones = "1:x";
  EXPECT_THROW(opts.Validate(), Error);
  opts.silence_phones = "1::2";
  EXPECT_THROW(opts.Validate(), Error);
  opts.silence_phones = "1";
  opts.silence_weight = -1.0f;
  EXPECT_THROW(opts.Validate(), Error);
}

TEST(PackedSymmetric, RoundTripsAndReadsKaldiText) {
  std::mt19937 rng(8);
  MatrixD a = Random(4, 4, &rng).cast<double>();
  a = a * a.transpose();
  for (bool binary : {true, false}) {
    std::ostringstream os;
    WritePackedSymmetric(os, binary, a);
    std::istringstream is(os.str());
    MatrixD b;
    ReadPackedSymmetric(is, binary, &b);
    EXPECT_TRUE(b.isApprox(a, binary ? 0.0 : 1e-6)) << b;
    if (binary) {
      // "DP " + size byte + int32 + 10 doubles.
      EXPECT_EQ(os.str().size(), 3u + 5u + 10u * 8u);
      std::istringstream cut(os.str().substr(0, 40));
      EXPECT_THROW(ReadPackedSymmetric(cut, true, &b), Error);
    }
  }
  // Kaldi's text form of [[1 2] [2 3]].
  std::istringstream kaldi("[\n1 \n2 3 ]\n");
  MatrixD c;
  ReadPackedSymmetric(kaldi, false, &c);
  ASSERT_EQ(c.rows(), 2);
  EXPECT_EQ(c(0, 1), 2.0);
  EXPECT_EQ(c(1, 0), 2.0);
  EXPECT_EQ(c(1, 1), 3.0);
  std::istringstream bad("[ 1 2 ]");
  EXPECT_THROW(ReadPackedSymmetric(bad, false, &c), Error);
}

// Phones 1 and 2, three states each, pdfs 0-2 and 3-5.
TransitionModel TwoPhoneModel() {
  HmmTopology topo = MakeStandardTopology({1, 2}, {});
  std::vector<TransitionModel::Tuple> tuples;
  for (int32 p = 1; p <= 2; ++p)
    for (int32 s = 0; s < 3; ++s) tuples.push_back({p, s, (p - 1) * 3 + s});
  return TransitionModel(topo, tuples);
}

TEST(GroupFramesByPdf, GroupsWeightsAndChecks) {
  TransitionModel tm = TwoPhoneModel();
  auto tid = [&](int32 phone, int32 state) {
    return tm.PairToTransitionId(
        tm.TupleToTransitionState(phone, state, (phone - 1) * 3 + state), 0);
  };
  // Frames: phone 1 state 0, phone 2 state 1, phone 1 state 0, phone 2 state 1.
  std::vector<int32> ali = {tid(1, 0), tid(2, 1), tid(1, 0), tid(2, 1)};
  MatrixF feats(4, 2);
  feats << 0, 1, 2, 3, 4, 5, 6, 7;
  std::vector<PdfFrames> groups;
  std::string error;
  ASSERT_TRUE(GroupFramesByPdf(tm, feats, ali, {}, 1.0f, &groups, &error));
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].pdf, 0);
  EXPECT_EQ(groups[0].frames, (std::vector<int32>{0, 2}));
  EXPECT_EQ(groups[1].pdf, 4);
  EXPECT_EQ(groups[1].feats(1, 1), 7.0f);
  EXPECT_EQ(groups[1].weights(0), 1.0f);
  // Phone 1 as silence at weight 0.25, then at 0 (its frames dropped).
  ASSERT_TRUE(GroupFramesByPdf(tm, feats, ali, {1}, 0.25f, &groups, &error));
  EXPECT_EQ(groups[0].weights(1), 0.25f);
  EXPECT_EQ(groups[1].weights(1), 1.0f);
  ASSERT_TRUE(GroupFramesByPdf(tm, feats, ali, {1}, 0.0f, &groups, &error));
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].pdf, 4);
  // Bad input: length, transition-id, NaN.
  EXPECT_FALSE(GroupFramesByPdf(tm, feats.topRows(3), ali, {}, 1.0f, &groups,
                                &error));
  EXPECT_NE(error.find("alignment has 4 frames, features 3"), std::string::npos)
      << error;
  std::vector<int32> bad = ali;
  bad[2] = 999;
  EXPECT_FALSE(GroupFramesByPdf(tm, feats, bad, {}, 1.0f, &groups, &error));
  feats(3, 0) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(GroupFramesByPdf(tm, feats, ali, {}, 1.0f, &groups, &error));
  EXPECT_NE(error.find("frame 3"), std::string::npos) << error;
}

}  // namespace
}  // namespace lipkit
