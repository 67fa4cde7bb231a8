// bsc/bsc-rest-gate-test.cc -- the rest gate: short pauses bridged, long
// ones at rest, a raised-cosine ramp (exact values, 1e-6).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-rest-gate.h"

#include <cmath>

#include <gtest/gtest.h>

#include "base/log.h"

namespace lipkit {
namespace {

VectorF Vad(const std::string &s) {  // "1110001" -> frames
  VectorF v(s.size());
  for (size_t i = 0; i < s.size(); ++i) v(i) = s[i] == '1' ? 1.0f : 0.0f;
  return v;
}

BscRestGateOptions Opts(float min_silence_frames, float ramp_frames) {
  BscRestGateOptions o;
  o.frame_rate = 10.0f;  // one frame = 0.1 s keeps the numbers readable
  o.min_silence = min_silence_frames / 10.0f;
  o.ramp = ramp_frames / 10.0f;
  return o;
}

TEST(ComputeRestGate, ShortInnerPausesCountAsSpeech) {
  VectorF g;
  // An inner pause of 2 frames is below 3: bridged.  One of 3 is a pause.
  ComputeRestGate(Opts(3, 0), Vad("1100110001"), &g);
  const float want[] = {1, 1, 1, 1, 1, 1, 0, 0, 0, 1};
  for (int t = 0; t < 10; ++t) EXPECT_FLOAT_EQ(g(t), want[t]) << t;
}

TEST(ComputeRestGate, PausesAtTheEndsRestHoweverShort) {
  VectorF g;
  ComputeRestGate(Opts(5, 0), Vad("0110"), &g);
  const float want[] = {0, 1, 1, 0};
  for (int t = 0; t < 4; ++t) EXPECT_FLOAT_EQ(g(t), want[t]) << t;
}

TEST(ComputeRestGate, RaisedCosineRampOnBothSides) {
  VectorF g;
  ComputeRestGate(Opts(0, 4), Vad("1000000001"), &g);
  auto ramp = [](int d) { return d >= 4 ? 0.0 : 0.5 * (1 + std::cos(M_PI * d / 4.0)); };
  const int dist[] = {0, 1, 2, 3, 4, 4, 3, 2, 1, 0};
  for (int t = 0; t < 10; ++t) EXPECT_NEAR(g(t), ramp(dist[t]), 1e-6) << t;
  EXPECT_NEAR(g(1), 0.5 * (1 + std::sqrt(0.5)), 1e-6);
}

TEST(ComputeRestGate, NoSpeechAtAllIsRestEverywhere) {
  VectorF g;
  ComputeRestGate(Opts(3, 2), Vad("0000"), &g);
  EXPECT_FLOAT_EQ(g.maxCoeff(), 0.0f);
  ComputeRestGate(Opts(3, 2), VectorF(0), &g);
  EXPECT_EQ(g.size(), 0);
}

TEST(ComputeRestGate, RejectsNaNAndBadOptions) {
  VectorF v = Vad("101"), g;
  v(1) = std::nanf("");
  EXPECT_THROW(ComputeRestGate(Opts(1, 1), v, &g), Error);
  BscRestGateOptions o;
  o.ramp = std::nanf("");
  EXPECT_THROW(o.Validate(), Error);
  o = BscRestGateOptions();
  o.min_silence = -1;
  EXPECT_THROW(o.Validate(), Error);
}

TEST(ComputeClosureGate, ClosesEveryRunHoweverShortWithRampsAtItsEnds) {
  BscClosureGateOptions opts;
  opts.ramp = 0.034f;  // 2.04 frames, rounded to 2: a run's end frames at 0.5
  VectorF open(12), gain;
  open << 1, 1, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0;
  ComputeClosureGate(opts, open, &gain);
  // One frame of closure (d = 1): 0.5; frames 5..8: 0.5, 0, 0, 0.5; the
  // last frame, a run at the end: d = 1 from frame 10, 0.5.
  const float want[] = {1, 1, 0.5f, 1, 1, 0.5f, 0, 0, 0.5f, 1, 1, 0.5f};
  for (int t = 0; t < 12; ++t) EXPECT_NEAR(gain(t), want[t], 1e-6) << t;
  EXPECT_EQ(gain(6), 0.0f);  // exactly
  opts.ramp = 0.0f;  // no ramp: every closure frame at 0
  ComputeClosureGate(opts, open, &gain);
  for (int t = 0; t < 12; ++t) EXPECT_EQ(gain(t), open(t)) << t;
  opts.ramp = -1.0f;
  EXPECT_THROW(ComputeClosureGate(opts, open, &gain), Error);
}

TEST(ApplyClosureGate, MovesTheFaceToThePoseWhereTheGainFalls) {
  const BscNames names = BscNames::Parse("jawOpen\nmouthClose\nmouthPressLeft\n", "test");
  const VectorF pose = ParseClosurePose("mouthClose=0.5,mouthPressLeft=0.25", names);
  ASSERT_EQ(pose.size(), 3);
  EXPECT_EQ(pose(0), 0.0f);
  EXPECT_EQ(pose(1), 0.5f);
  MatrixF bsc(3, 3);
  bsc << 0.4f, 0, 0, 0.4f, 0, 0, 0.4f, 0, 0;
  VectorF gain(3);
  gain << 1, 0.5f, 0;
  ApplyClosureGate(gain, pose, 0, &bsc);
  EXPECT_FLOAT_EQ(bsc(0, 0), 0.4f);   // gain 1: untouched
  EXPECT_FLOAT_EQ(bsc(1, 0), 0.2f);   // half way
  EXPECT_FLOAT_EQ(bsc(1, 1), 0.25f);
  EXPECT_FLOAT_EQ(bsc(2, 0), 0.0f);   // gain 0: the pose
  EXPECT_FLOAT_EQ(bsc(2, 2), 0.25f);
  EXPECT_THROW(ParseClosurePose("mouthSmileLeft=0.2", names), Error);
  EXPECT_THROW(ParseClosurePose("mouthClose=1.5", names), Error);
  EXPECT_THROW(ParseClosurePose("mouthClose=0.1,mouthClose=0.2", names), Error);
  EXPECT_THROW(ParseClosurePose("mouthClose", names), Error);
  EXPECT_EQ(ParseClosurePose("", names), VectorF::Zero(3));
  MatrixF two(2, 3);
  two.setZero();
  EXPECT_THROW(ApplyClosureGate(gain, VectorF::Zero(2), 1, &two), Error);
}

TEST(ApplyRestGate, ScalesRowsAndToleratesAFewFrames) {
  MatrixF m = MatrixF::Constant(4, 2, 0.8f);
  VectorF g(3);
  g << 1.0f, 0.5f, 0.0f;
  ApplyRestGate(g, 1, &m);
  EXPECT_FLOAT_EQ(m(0, 1), 0.8f);
  EXPECT_FLOAT_EQ(m(1, 0), 0.4f);
  EXPECT_FLOAT_EQ(m(2, 1), 0.0f);
  EXPECT_FLOAT_EQ(m(3, 0), 0.0f);  // the missing frame takes the last gain
  MatrixF n = MatrixF::Constant(6, 2, 1.0f);
  EXPECT_THROW(ApplyRestGate(g, 2, &n), Error);
}

}  // namespace
// The gates go in after the scaling and before the clamping: a peak scaled
// past 1 falls with the gain instead of sitting at 1; the closure gate's
// pose comes before the rest gate's gain.
TEST(PostprocessBscGated, GatesBetweenScalingAndClamping) {
  BscPostprocessOptions opts;
  opts.median_window = 1;
  opts.bias_window = 0;
  const VectorD scales = VectorD::Constant(2, 2.0);
  MatrixF in(3, 2), out;
  in << 0.8f, 0.1f, 0.8f, 0.1f, 0.8f, 0.1f;
  VectorF rest(3), closure(3), pose(2);
  rest << 1, 0.5f, 1;
  closure << 1, 1, 0;
  pose << 0.3f, 0.6f;
  PostprocessBscGated(opts, scales, &rest, nullptr, pose, 0, in, &out);
  EXPECT_FLOAT_EQ(out(0, 0), 1.0f);  // 1.6, clamped
  EXPECT_FLOAT_EQ(out(1, 0), 0.8f);  // 1.6 x 0.5, not 1 x 0.5
  EXPECT_FLOAT_EQ(out(1, 1), 0.1f);
  PostprocessBscGated(opts, scales, &rest, &closure, pose, 0, in, &out);
  EXPECT_FLOAT_EQ(out(2, 0), 0.3f);  // the pose
  EXPECT_FLOAT_EQ(out(2, 1), 0.6f);
  EXPECT_FLOAT_EQ(out(1, 0), 0.8f);
  PostprocessBscGated(opts, scales, nullptr, nullptr, pose, 0, in, &out);
  MatrixF plain;
  PostprocessBsc(opts, scales, in, &plain);
  EXPECT_EQ(out, plain);
}

}  // namespace lipkit
