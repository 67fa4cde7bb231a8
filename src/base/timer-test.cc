// base/timer-test.cc
#include "base/timer.h"

#include <gtest/gtest.h>

namespace lipkit {
namespace {

TEST(ProgressLogger, DescribesDoneTotalRateAndEta) {
  std::string s = ProgressLogger::Describe("frames", 250, 1000, 5.0);
  EXPECT_EQ(s, "250/1000 frames (25.0%), 50.0/s, elapsed 5.0s, ETA 15.0s");
  std::string u = ProgressLogger::Describe("utterances", 7, 0, 2.0);
  EXPECT_EQ(u, "7 utterances, 3.5/s, elapsed 2.0s");
}

TEST(Timer, ElapsedIsMonotonic) {
  Timer t;
  double a = t.Elapsed();
  double b = t.Elapsed();
  EXPECT_GE(a, 0.0);
  EXPECT_GE(b, a);
}

}  // namespace
}  // namespace lipkit
