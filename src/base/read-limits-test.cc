// base/read-limits-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "base/read-limits.h"

#include <gtest/gtest.h>

#include <string>

#include "base/log.h"

namespace lipkit {
namespace {

std::string ErrorOf(const std::string &what, std::initializer_list<int64> dims) {
  try {
    CheckReadSize(what, dims);
  } catch (const Error &e) {
    return e.what();
  }
  return "";
}

TEST(CheckReadSize, AcceptsUpToTheLimitAndReturnsTheCount) {
  EXPECT_EQ(CheckReadSize("x", 3, 4), 12);
  EXPECT_EQ(CheckReadSize("x", 0, 1 << 30, 1 << 30), 0);
  EXPECT_EQ(CheckReadSize("x", kDefaultMaxReadElements), kDefaultMaxReadElements);
}

TEST(CheckReadSize, RefusesHugeAndNegativeWithoutOverflow) {
  std::string e = ErrorOf("FM", {1000000, 1000000});
  EXPECT_NE(e.find("Reading FM: impossible dimensions 1000000 x 1000000 (1000000000000 "
                   "elements, more than the limit of 2147483647"),
            std::string::npos)
      << e;
  // The product of these overflows int64; it is refused, not wrapped.
  e = ErrorOf("PNG a.png", {int64(1) << 40, int64(1) << 40, int64(1) << 40});
  EXPECT_NE(e.find("impossible dimensions 1099511627776 x 1099511627776 x "
                   "1099511627776"),
            std::string::npos)
      << e;
  e = ErrorOf("FV", {-2});
  EXPECT_NE(e.find("impossible dimensions -2 (negative"), std::string::npos) << e;
  EXPECT_EQ(ErrorOf("x", {kDefaultMaxReadElements + 1}).empty(), false);
}

TEST(CheckReadSize, TheLimitCanBeLowered) {
  SetMaxReadElements(100);
  EXPECT_EQ(MaxReadElements(), 100);
  EXPECT_EQ(CheckReadSize("x", 10, 10), 100);
  std::string e = ErrorOf("audio a.wav", {101, 1});
  EXPECT_NE(e.find("more than the limit of 100;"), std::string::npos) << e;
  SetMaxReadElements(0);
  EXPECT_EQ(MaxReadElements(), kDefaultMaxReadElements);
  SetMaxReadElements(kDefaultMaxReadElements * 4);  // never above the default
  EXPECT_EQ(MaxReadElements(), kDefaultMaxReadElements);
}

}  // namespace
}  // namespace lipkit
