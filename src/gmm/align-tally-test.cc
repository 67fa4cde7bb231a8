// gmm/align-tally-test.cc -- the alignment programs' counts and exit rule.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <gtest/gtest.h>

#include "gmm/gmm-train.h"

namespace lipkit {
namespace {

TEST(AlignTally, CountsAndExitRule) {
  AlignTally tally;
  EXPECT_FALSE(tally.Succeeded(1.0f));  // nothing aligned
  EXPECT_TRUE(tally.Record("a", AlignStatus::kOk, false, 40, "", -10.0, 10));
  EXPECT_TRUE(tally.Record("b", AlignStatus::kOk, true, 40, "", -30.0, 20));
  EXPECT_FALSE(tally.Record("c", AlignStatus::kNoPath, true, 40, "no path", 0, 5));
  tally.Fail();
  // 2 done, 2 failed: within a fraction of 0.5, not of 0.4.
  EXPECT_TRUE(tally.Succeeded(0.5f));
  EXPECT_FALSE(tally.Succeeded(0.4f));
  // Average score per frame over aligned frames only: -40 / 30.
  const std::string s = tally.Summary(2.0, "; extra");
  EXPECT_NE(s.find("Done 2, errors on 2, retried 2"), std::string::npos) << s;
  EXPECT_NE(s.find("-1.33333 over 30 frames (15 frames per second; extra)."),
            std::string::npos) << s;
}

}  // namespace
}  // namespace lipkit
