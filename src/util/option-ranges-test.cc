// util/option-ranges-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "util/option-ranges.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "base/log.h"

namespace lipkit {
namespace {

std::string RealError(double v, double lo, double hi) {
  try {
    CheckRealOption("dither", v, lo, hi);
  } catch (const Error &e) {
    return e.what();
  }
  return "";
}

TEST(CheckRealOption, RejectsNanInfinityAndOutOfRange) {
  EXPECT_EQ(RealError(0.0, 0.0, 1.0), "");
  EXPECT_EQ(RealError(1.0, 0.0, 1.0), "");
  std::string e = RealError(std::nan(""), 0.0, 32768.0);
  EXPECT_NE(e.find("--dither=nan is out of range: expected a finite number in "
                   "[0, 32768]"),
            std::string::npos)
      << e;
  e = RealError(std::numeric_limits<double>::infinity(), 0, 1e9);
  EXPECT_NE(e.find("--dither=inf is out of range"), std::string::npos) << e;
  EXPECT_NE(RealError(-0.5, 0, 1), "");
  EXPECT_NE(RealError(1.5, 0, 1), "");
}

TEST(CheckIntOption, NamesTheOptionAndTheRange) {
  EXPECT_NO_THROW(CheckIntOption("num-mel-bins", 40, 3, 4096));
  try {
    CheckIntOption("num-mel-bins", 100000000, 3, 4096);
    FAIL() << "no error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("--num-mel-bins=100000000 is out of "
                                         "range: expected an integer in [3, "
                                         "4096]"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lipkit
