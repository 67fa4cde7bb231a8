// eval/lip-eval-test.cc -- pauses from voice activity, and the frame classes
// with vowels (exact: frame indices).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "eval/lip-eval.h"

#include <gtest/gtest.h>

#include "base/log.h"

namespace lipkit {
namespace {

TEST(VadPauses, RunsOfUnvoicedFramesInSeconds) {
  VectorF v(8);
  v << 0, 0, 1, 1, 0, 1, 0, 0;
  std::vector<TimeInterval> p = VadPauses(v, 10.0);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p[0].start, 0.0);
  EXPECT_DOUBLE_EQ(p[0].end, 0.2);
  EXPECT_DOUBLE_EQ(p[1].start, 0.4);
  EXPECT_DOUBLE_EQ(p[1].end, 0.5);
  EXPECT_DOUBLE_EQ(p[2].start, 0.6);
  EXPECT_DOUBLE_EQ(p[2].end, 0.8);
  EXPECT_TRUE(VadPauses(VectorF::Ones(4), 10.0).empty());
}

TEST(ClassifyLipFrames, VowelsAndBilabialsByTheirMiddleAndPausesByMargin) {
  // 10 fps: a vowel 0.0-0.8 s (core 0.5: 0.2-0.6), a bilabial 0.8-1.2 s
  // (core 0.9-1.1), a pause 1.2-2.0 s (margin 0.1: 1.3-1.9).
  std::vector<int32> c = ClassifyLipFrames({{0.8, 1.2}}, {{1.2, 2.0}}, 21, 10.0, 0.5, 0.1,
                                           {{0.0, 0.8}});
  std::vector<int32> want(21, kLipOther);
  for (int t = 2; t <= 6; ++t) want[t] = kLipVowel;
  for (int t = 9; t <= 11; ++t) want[t] = kLipBilabial;
  for (int t = 13; t <= 19; ++t) want[t] = kLipPause;
  EXPECT_EQ(c, want);
}

TEST(LipEvalOptions, RejectsNaNAndOutOfRange) {
  LipEvalOptions o;
  o.Validate();
  o.min_pause = std::nan("");
  EXPECT_THROW(o.Validate(), Error);
  o = LipEvalOptions();
  o.metrics.open_mm = 1.0f;  // below --closed-mm
  EXPECT_THROW(o.Validate(), Error);
  o = LipEvalOptions();
  o.frame_rate = 0;
  EXPECT_THROW(o.Validate(), Error);
}

}  // namespace
}  // namespace lipkit
