// bsc/bsc-error-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "base/log.h"

namespace lipkit {
namespace {

TEST(BscError, MatchesColumnsByNameAndAveragesOverFrames) {
  BscNames ref_names({"a", "b", "c"}, "ref");
  BscNames hyp_names({"c", "a"}, "hyp");
  BscErrorAccumulator acc(ref_names, hyp_names, {});
  ASSERT_EQ(acc.ScoredNames(), (std::vector<std::string>{"c", "a"}));
  MatrixF ref(2, 3), hyp(2, 2);
  ref << 0.1f, 9.0f, 0.5f,  //
      0.2f, 9.0f, 0.5f;
  hyp << 0.4f, 0.1f,  //
      0.5f, 0.0f;
  EXPECT_EQ(acc.Accumulate(ref, hyp, 0), 2);
  MatrixF ref2(1, 3), hyp2(1, 2);
  ref2 << 1.0f, 0.0f, 0.0f;
  hyp2 << 0.3f, 0.0f;
  acc.Accumulate(ref2, hyp2, 0);
  // c: |0.5-0.4| + |0.5-0.5| + |0-0.3| = 0.4 over 3 frames.
  EXPECT_NEAR(acc.Mae(0), 0.4 / 3, 1e-7);
  // a: 0 + 0.2 + 1.0 = 1.2 over 3 frames.
  EXPECT_NEAR(acc.Mae(1), 1.2 / 3, 1e-7);
  EXPECT_NEAR(acc.OverallMae(), 1.6 / 6, 1e-7);
  std::ostringstream os;
  acc.PrintTable(os);
  EXPECT_EQ(os.str(),
            "# coefficient mae (3 frames)\nc 0.133333\na 0.400000\n"
            "OVERALL 0.266667\n");
}

TEST(BscError, SubsetAndErrors) {
  BscNames names({"jawOpen", "eyeBlinkLeft", "mouthClose"}, "names");
  BscErrorAccumulator acc(names, names, {"jawOpen", "mouthClose"});
  MatrixF r = MatrixF::Zero(4, 3), h = MatrixF::Zero(5, 3);
  h.col(1).setConstant(1.0f);  // not scored
  h(0, 0) = 0.4f;
  double utt_mae = -1;
  EXPECT_EQ(acc.Accumulate(r, h, 1, &utt_mae), 4);  // lengths within tolerance
  EXPECT_NEAR(utt_mae, 0.4 / 8, 1e-7);
  EXPECT_NEAR(acc.OverallMae(), 0.4 / 8, 1e-7);
  EXPECT_THROW(acc.Accumulate(r, MatrixF::Zero(6, 3), 1), Error);
  EXPECT_THROW(acc.Accumulate(r, MatrixF::Zero(4, 2), 1), Error);
  MatrixF bad = MatrixF::Zero(4, 3);
  bad(2, 2) = NAN;
  EXPECT_THROW(acc.Accumulate(r, bad, 0), Error);
  EXPECT_EQ(acc.NumFrames(), 4);  // failed calls add nothing
  EXPECT_THROW(BscErrorAccumulator(names, names, {"tongueOut"}), Error);
}

}  // namespace
}  // namespace lipkit
