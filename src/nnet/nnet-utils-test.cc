// nnet/nnet-utils-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nnet/nnet-utils.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "base/log.h"
#include "nnet/nnet-proto.h"

namespace lipkit {
namespace {

TEST(ParseIndexList, RangesAndErrors) {
  std::vector<int32> v;
  ParseIndexList("0,2,4:6", 8, &v);
  EXPECT_EQ(v, (std::vector<int32>{0, 2, 4, 5, 6}));
  EXPECT_THROW(ParseIndexList("1,9", 8, &v), Error);
  EXPECT_THROW(ParseIndexList("a", 8, &v), Error);
  EXPECT_THROW(ParseIndexList("3:1", 8, &v), Error);
}

Nnet<float> Make(uint32 seed) {
  std::istringstream is(
      "<Splice> <InputDim> 2 <LeftContext> 1\n"
      "<AffineTransform> <OutputDim> 3\n<Softmax>\n");
  Nnet<float> n;
  InitNnetFromProto(is, "p", seed, &n);
  return n;
}

TEST(AverageNnets, WeightedMeanOfParameters) {
  Nnet<float> a = Make(1), b = Make(2), avg;
  AverageNnets({&a, &b}, {1.0, 3.0}, &avg);
  VectorF pa, pb, pavg;
  a.GetParams(&pa);
  b.GetParams(&pb);
  avg.GetParams(&pavg);
  EXPECT_LT((pavg - (0.25f * pa + 0.75f * pb)).cwiseAbs().maxCoeff(), 1e-6);
  Nnet<float> c = Make(1);
  c.RemoveComponent(2);
  EXPECT_THROW(AverageNnets({&a, &c}, {}, &avg), Error);
}

TEST(PdfPrior, SubtractsScaledLogPrior) {
  VectorD counts(3);
  counts << 1, 3, 0;
  PdfPrior prior(counts, 0.5);
  MatrixF lp = MatrixF::Zero(2, 3);
  prior.SubtractOnLogPost(&lp);
  EXPECT_NEAR(lp(1, 0), -0.5 * std::log(0.25), 1e-6);
  EXPECT_NEAR(lp(0, 1), -0.5 * std::log(0.75), 1e-6);
  EXPECT_LT(lp(0, 2), -1e9);  // never-seen class
  MatrixF wrong(1, 4);
  EXPECT_THROW(prior.SubtractOnLogPost(&wrong), Error);
}

}  // namespace
}  // namespace lipkit
