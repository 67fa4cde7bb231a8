// nnet/nnet-int8-test.cc -- the int8 network against the float one.
// Tolerances: an int8 affine layer on Gaussian data has an RMS error within
// 3% of the RMS of the float outputs (8-bit grids on both sides: about
// max|x| max|w| / (127^2 sqrt(3)) per product, max ~ 3 sigma); the VNNI and portable
// kernels agree exactly (integer sums); rows are quantised on their own, so
// any split of the rows gives identical outputs.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "nnet/nnet-int8.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "base/log.h"
#include "nnet/nnet-proto.h"

namespace lipkit {
namespace {

MatrixF Gauss(int64 r, int64 c, uint32 seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<float> n(0.0f, 1.0f);
  MatrixF m(r, c);
  for (int64 i = 0; i < m.size(); ++i) m.data()[i] = n(gen);
  return m;
}

TEST(Int8Affine, CloseToFloatAndKernelsAgree) {
  for (int32 in : {1, 7, 70, 300}) {
    for (int32 out : {1, 16, 33}) {
      const MatrixF w = Gauss(out, in, 1 + in), x = Gauss(9, in, 2 + out);
      const VectorF b = Gauss(out, 1, 3).col(0);
      const MatrixF ref = (x * w.transpose()).rowwise() + b.transpose();
      Int8Affine a(w, b);
      MatrixF y(9, out), yp(9, out);
      a.Forward(x.data(), 9, y.data());
      const double rms_err = std::sqrt((y - ref).array().square().mean()),
                   rms = std::sqrt(ref.array().square().mean());
      EXPECT_LE(rms_err, 0.03 * rms) << in << "x" << out;
      Int8ForcePortable(true);
      a.Forward(x.data(), 9, yp.data());
      Int8ForcePortable(false);
      EXPECT_EQ((y - yp).cwiseAbs().maxCoeff(), 0.0f) << in << "x" << out;
      // Row by row: the same numbers.
      for (int64 r = 0; r < 9; ++r) {
        VectorF one(out);
        a.Forward(x.row(r).data(), 1, one.data());
        EXPECT_EQ((one.transpose() - y.row(r)).cwiseAbs().maxCoeff(), 0.0f);
      }
    }
  }
}

TEST(Int8Affine, ZeroRowsAndNonFinite) {
  const MatrixF w = Gauss(5, 8, 4);
  Int8Affine a(w, VectorF::Zero(5));
  MatrixF x = MatrixF::Zero(2, 8), y(2, 5);
  a.Forward(x.data(), 2, y.data());
  EXPECT_EQ(y.cwiseAbs().maxCoeff(), 0.0f);
  x(1, 3) = NAN;
  EXPECT_THROW(a.Forward(x.data(), 2, y.data()), Error);
  MatrixF bad = w;
  bad(0, 0) = INFINITY;
  EXPECT_THROW(Int8Affine(bad, VectorF::Zero(5)), Error);
}

TEST(Int8Nnet, ConvolutionNetworkCloseToFloat) {
  std::istringstream is(
      "<GlobalNormalize> <InputDim> 20\n"
      "<Splice> <LeftContext> 3 <RightContext> 3\n"
      "<TimeFreqConvolution> <NumFrames> 7 <PatchBins> 5 <PatchStep> 3 <NumFilters> 6\n"
      "<Selu>\n<AffineTransform> <OutputDim> 40\n<Selu>\n"
      "<LinearTransform> <OutputDim> 16\n<AffineTransform> <OutputDim> 8\n");
  Nnet<BaseFloat> nnet;
  InitNnetFromProto(is, "test", 5, &nnet);
  Int8Nnet q(&nnet);
  EXPECT_EQ(q.NumQuantized(), 4);
  const MatrixF x = Gauss(50, 20, 6);
  MatrixF ref, y;
  nnet.Feedforward(x, &ref);
  q.Feedforward(x, &y, 0, -1);
  ASSERT_EQ(y.rows(), 50);
  const double mae = (y - ref).cwiseAbs().mean();
  EXPECT_LE(mae, 0.02 * ref.cwiseAbs().mean());
  // Segments compose: [0, 3) then [3, end) equals the whole.
  MatrixF mid, y2;
  q.Feedforward(x, &mid, 0, 3);
  q.Feedforward(mid, &y2, 3, -1);
  EXPECT_EQ((y2 - y).cwiseAbs().maxCoeff(), 0.0f);
}

}  // namespace
}  // namespace lipkit
