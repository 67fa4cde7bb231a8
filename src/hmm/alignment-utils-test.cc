// hmm/alignment-utils-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "hmm/alignment-utils.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace lipkit {
namespace {

std::vector<int32> Iota(int32 n) {
  std::vector<int32> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

TEST(ResampleAlignment, RoundNumbers) {
  std::vector<int32> out;
  ResampleAlignment(Iota(10), 100, 50, &out);
  EXPECT_EQ(out, (std::vector<int32>{1, 3, 5, 7, 9}));
  ResampleAlignment(Iota(4), 100, 200, &out);
  EXPECT_EQ(out, (std::vector<int32>{0, 0, 1, 1, 2, 2, 3, 3}));
  ResampleAlignment(Iota(7), 100, 100, &out);
  EXPECT_EQ(out, Iota(7));
  // 100 -> 60: centres at 1/120, 3/120, ... s fall in frames 0 2 4 5 7 9.
  ResampleAlignment(Iota(10), 100, 60, &out);
  EXPECT_EQ(out, (std::vector<int32>{0, 2, 4, 5, 7, 9}));
  // One second is 100 frames in, 60 out.
  EXPECT_EQ(ResampledLength(100, 100, 60), 60);
  EXPECT_EQ(ResampledLength(1, 100, 60), 1);
  EXPECT_EQ(ResampledLength(0, 100, 60), 0);
  ResampleAlignment({}, 100, 60, &out);
  EXPECT_TRUE(out.empty());
}

// Checks the defining property with exact integer arithmetic: output frame
// j's centre (2j+1)/(2 out) lies in input frame out[j], and the number of
// output frames is the number of centres before the end of the input.
void CheckExact(int32 T, int64 in, int64 out_rate) {
  std::vector<int32> out;
  ResampleAlignment(Iota(T), in, out_rate, &out);
  for (size_t j = 0; j < out.size(); ++j) {
    int64 i = out[j], c = (2 * static_cast<int64>(j) + 1) * in;  // centre * 2 in out
    ASSERT_LE(2 * out_rate * i, c) << "j " << j;
    ASSERT_LT(c, 2 * out_rate * (i + 1)) << "j " << j;
  }
  int64 n = static_cast<int64>(out.size());
  EXPECT_LT((2 * (n - 1) + 1) * in, 2 * out_rate * static_cast<int64>(T));
  EXPECT_GE((2 * n + 1) * in, 2 * out_rate * static_cast<int64>(T));
}

TEST(ResampleAlignment, LongUtterances) {
  CheckExact(360000, 100, 60);  // one hour
  CheckExact(360001, 100, 60);
  CheckExact(123457, 100, 30);
  CheckExact(100003, 60, 100);
  std::vector<int32> out;
  ResampleAlignment(Iota(360000), 100, 60, &out);
  EXPECT_EQ(out.size(), 216000u);
  EXPECT_EQ(out.back(), 359999);
}

TEST(ResampleAlignment, NonIntegerRate) {
  // 59.94 fps (NTSC) from 100 fps over 10 minutes, against long double.
  const int32 T = 60000;
  std::vector<int32> out;
  ResampleAlignment(Iota(T), 100.0, 59.94, &out);
  EXPECT_EQ(out.size(), 35964u);
  for (size_t j = 0; j < out.size(); ++j) {
    long double c = (j + 0.5L) / 59.94L;
    ASSERT_LE(out[j] / 100.0L, c + 1e-12L);
    ASSERT_GT((out[j] + 1) / 100.0L, c - 1e-12L);
  }
}

}  // namespace
}  // namespace lipkit
