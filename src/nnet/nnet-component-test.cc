// nnet/nnet-component-test.cc -- every component's backward pass against
// central finite differences in double precision, and forward passes
// against direct references.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nnet/nnet-component.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "base/log.h"
#include "util/io-funcs.h"

namespace lipkit {
namespace {

typedef Component<double> CompD;

// Finite-difference step and tolerance: with h = 1e-5 in double the central
// difference error is O(h^2 * f''') ~ 1e-10 plus rounding ~1e-11 / h, so a
// relative error of 1e-6 separates a correct gradient from a wrong one by
// many orders of magnitude.
const double kStep = 1e-5;
const double kTol = 1e-6;

MatrixD RandomMatrix(int32 rows, int32 cols, GaussRandom *rng,
                     double scale = 1.0) {
  MatrixD m(rows, cols);
  for (int32 i = 0; i < rows; i++)
    for (int32 j = 0; j < cols; j++) {
      double v = scale * rng->Next();
      // Keep away from kinks (ReLU, SELU at 0) so the difference is smooth.
      if (std::fabs(v) < 1e-3) v = v < 0 ? -1e-3 : 1e-3;
      m(i, j) = v;
    }
  return m;
}

std::unique_ptr<CompD> FromProto(const std::string &line, int32 in_dim,
                                 uint32 seed = 1) {
  GaussRandom rng(seed);
  ProtoLine p(line, "test");
  return CompD::NewFromProto(&p, in_dim, &rng);
}

// Objective sum(R .* f(X)); its derivative with respect to f(X) is R.
double Objective(const CompD &c, const MatrixD &x, const MatrixD &r) {
  MatrixD y;
  c.Propagate(x, &y);
  return (y.array() * r.array()).sum();
}

double RelErr(const VectorD &a, const VectorD &b) {
  double scale = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  return (a - b).cwiseAbs().maxCoeff() / std::max(scale, 1e-12);
}

void CheckInputGradient(const CompD &c, int32 rows, uint32 seed = 3) {
  GaussRandom rng(seed);
  MatrixD x = RandomMatrix(rows, c.InputDim(), &rng);
  MatrixD r = RandomMatrix(rows, c.OutputDim(), &rng);
  MatrixD y, dx;
  c.Propagate(x, &y);
  c.Backprop(x, y, r, &dx);
  ASSERT_EQ(dx.rows(), rows);
  ASSERT_EQ(dx.cols(), c.InputDim());
  VectorD analytic(x.size()), numeric(x.size());
  int32 k = 0;
  for (int32 i = 0; i < rows; i++)
    for (int32 j = 0; j < x.cols(); j++, k++) {
      MatrixD xp = x, xm = x;
      xp(i, j) += kStep;
      xm(i, j) -= kStep;
      numeric(k) = (Objective(c, xp, r) - Objective(c, xm, r)) / (2 * kStep);
      analytic(k) = dx(i, j);
    }
  EXPECT_LT(RelErr(analytic, numeric), kTol) << c.Type();
}

void CheckParamGradient(CompD *c, int32 rows, uint32 seed = 5) {
  auto *u = dynamic_cast<UpdatableComponent<double> *>(c);
  ASSERT_TRUE(u != nullptr);
  GaussRandom rng(seed);
  MatrixD x = RandomMatrix(rows, c->InputDim(), &rng);
  MatrixD r = RandomMatrix(rows, c->OutputDim(), &rng);
  VectorD grad, params;
  u->ComputeGradient(x, r, &grad);
  u->GetParams(&params);
  ASSERT_EQ(grad.size(), params.size());
  VectorD numeric(params.size());
  for (int32 k = 0; k < params.size(); k++) {
    VectorD p = params;
    p(k) += kStep;
    u->SetParams(p);
    double fp = Objective(*c, x, r);
    p(k) -= 2 * kStep;
    u->SetParams(p);
    double fm = Objective(*c, x, r);
    numeric(k) = (fp - fm) / (2 * kStep);
  }
  u->SetParams(params);
  EXPECT_LT(RelErr(grad, numeric), kTol) << c->Type();
}

TEST(ComponentGradient, Affine) {
  auto c = FromProto("<AffineTransform> <OutputDim> 5 <BiasRange> 1", 4);
  CheckInputGradient(*c, 3);
  CheckParamGradient(c.get(), 3);
}

TEST(ComponentGradient, LinearHasNoBias) {
  auto c = FromProto("<LinearTransform> <OutputDim> 3", 6);
  auto *u = dynamic_cast<UpdatableComponent<double> *>(c.get());
  EXPECT_EQ(u->NumParams(), 18);
  EXPECT_FALSE(u->HasBias());
  CheckInputGradient(*c, 4);
  CheckParamGradient(c.get(), 4);
}

TEST(ComponentGradient, ConvolutionStride1) {
  auto c = FromProto(
      "<TimeFreqConvolution> <NumFrames> 3 <NumBins> 7 <PatchBins> 3 "
      "<NumFilters> 4 <BiasRange> 1",
      21);
  EXPECT_EQ(c->OutputDim(), 5 * 4);
  CheckInputGradient(*c, 2);
  CheckParamGradient(c.get(), 2);
}

TEST(ComponentGradient, ConvolutionStride2) {
  auto c = FromProto(
      "<TimeFreqConvolution> <NumFrames> 2 <NumBins> 8 <PatchBins> 3 "
      "<PatchStep> 2 <NumFilters> 3 <BiasRange> 1",
      16);
  EXPECT_EQ(c->OutputDim(), 3 * 3);  // positions 0, 2, 4
  CheckInputGradient(*c, 3);
  CheckParamGradient(c.get(), 3);
}

TEST(ComponentGradient, Splice) {
  auto c = FromProto("<Splice> <Offsets> -2,0,1", 3);
  EXPECT_EQ(c->OutputDim(), 9);
  EXPECT_FALSE(c->IsFrameLocal());
  CheckInputGradient(*c, 4);  // 4 frames: the edges are clamped
}

TEST(ComponentGradient, GlobalNormalize) {
  auto c = std::make_unique<GlobalNormalize<double>>(3, 3);
  VectorD sum(3), sum_sq(3);
  sum << 1.0, -2.0, 4.0;
  sum_sq << 3.0, 5.0, 20.0;
  c->SetFromStats(sum, sum_sq, 2.0);
  EXPECT_NEAR(c->mean()(1), -1.0, 1e-12);
  EXPECT_NEAR(c->inv_stddev()(1), 1.0 / std::sqrt(1.5), 1e-12);
  CheckInputGradient(*c, 3);
}

TEST(ComponentGradient, Nonlinearities) {
  for (const char *type : {"<Selu>", "<Sigmoid>", "<Tanh>",
                           "<RectifiedLinear>", "<Softmax>", "<LogSoftmax>"}) {
    auto c = FromProto(type, 6);
    CheckInputGradient(*c, 3);
  }
}

TEST(Selu, MatchesDefinition) {
  auto c = FromProto("<Selu>", 3);
  MatrixD x(1, 3), y;
  x << 1.0, -1.0, 0.0;
  c->Propagate(x, &y);
  EXPECT_NEAR(y(0, 0), 1.0507009873554805, 1e-12);
  EXPECT_NEAR(y(0, 1), 1.0507009873554805 * 1.6732632423543772 *
                           (std::exp(-1.0) - 1.0), 1e-12);
  EXPECT_EQ(y(0, 2), 0.0);
}

TEST(Softmax, RowsSumToOneAndLogSoftmaxAgrees) {
  GaussRandom rng(9);
  MatrixD x = RandomMatrix(4, 7, &rng, 30.0);  // large logits: overflow test
  MatrixD y, ly;
  FromProto("<Softmax>", 7)->Propagate(x, &y);
  FromProto("<LogSoftmax>", 7)->Propagate(x, &ly);
  for (int32 r = 0; r < 4; r++) EXPECT_NEAR(y.row(r).sum(), 1.0, 1e-12);
  EXPECT_LT((ly.array().exp() - y.array()).abs().maxCoeff(), 1e-12);
}

// Direct convolution as the definition reads, against im2col + GEMM.
TEST(TimeFreqConvolution, MatchesDirectConvolution) {
  const int32 frames = 3, bins = 9, patch = 4, step = 2, filters = 3;
  auto c = FromProto(
      "<TimeFreqConvolution> <NumFrames> 3 <NumBins> 9 <PatchBins> 4 "
      "<PatchStep> 2 <NumFilters> 3 <BiasRange> 1",
      frames * bins);
  auto &u = dynamic_cast<UpdatableComponent<double> &>(*c);
  GaussRandom rng(11);
  MatrixD x = RandomMatrix(2, frames * bins, &rng), y;
  c->Propagate(x, &y);
  const int32 positions = (bins - patch) / step + 1;
  ASSERT_EQ(y.cols(), positions * filters);
  for (int32 n = 0; n < 2; n++)
    for (int32 p = 0; p < positions; p++)
      for (int32 f = 0; f < filters; f++) {
        double s = u.bias()(f);
        for (int32 t = 0; t < frames; t++)
          for (int32 b = 0; b < patch; b++)
            s += u.weights()(f, t * patch + b) * x(n, t * bins + p * step + b);
        EXPECT_NEAR(y(n, p * filters + f), s, 1e-12);
      }
}

TEST(Splice, ClampsAtEdges) {
  auto c = FromProto("<Splice> <LeftContext> 1 <RightContext> 1", 1);
  MatrixD x(3, 1), y;
  x << 10, 20, 30;
  c->Propagate(x, &y);
  MatrixD expected(3, 3);
  expected << 10, 10, 20, 10, 20, 30, 20, 30, 30;
  EXPECT_EQ(y, expected);
}

// The float components (sgemm) agree with the double ones (dgemm).
TEST(Component, FloatMatchesDouble) {
  GaussRandom rng(13);
  ProtoLine pd("<TimeFreqConvolution> <NumFrames> 5 <NumBins> 10 "
               "<PatchBins> 4 <NumFilters> 6", "test");
  GaussRandom r1(2), r2(2);
  auto cd = Component<double>::NewFromProto(&pd, 50, &r1);
  ProtoLine pf("<TimeFreqConvolution> <NumFrames> 5 <NumBins> 10 "
               "<PatchBins> 4 <NumFilters> 6", "test");
  auto cf = Component<float>::NewFromProto(&pf, 50, &r2);
  MatrixD x = RandomMatrix(8, 50, &rng), yd;
  MatrixF yf;
  cd->Propagate(x, &yd);
  cf->Propagate(x.cast<float>(), &yf);
  EXPECT_LT((yd - yf.cast<double>()).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(UpdatableComponent, MomentumStep) {
  auto c = FromProto("<AffineTransform> <OutputDim> 2", 3);
  auto &u = dynamic_cast<UpdatableComponent<double> &>(*c);
  GaussRandom rng(4);
  MatrixD x = RandomMatrix(5, 3, &rng), r = RandomMatrix(5, 2, &rng);
  VectorD p0, g, p2;
  u.GetParams(&p0);
  u.ComputeGradient(x, r, &g);
  SgdOptions opts;
  opts.learn_rate = 0.1;
  opts.momentum = 0.5;
  // The gradient does not depend on the parameters here (linear in W).
  u.Update(x, r, opts);
  u.Update(x, r, opts);
  u.GetParams(&p2);
  VectorD expected = p0 - 0.1 * g - 0.1 * (0.5 * g + g);
  EXPECT_LT((p2 - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(UpdatableComponent, FrozenIsNotUpdated) {
  auto c = FromProto("<AffineTransform> <OutputDim> 2 <LearnRateCoef> 0 "
                     "<BiasLearnRateCoef> 0", 3);
  auto &u = dynamic_cast<UpdatableComponent<double> &>(*c);
  EXPECT_TRUE(u.IsFrozen());
  GaussRandom rng(4);
  MatrixD x = RandomMatrix(5, 3, &rng), r = RandomMatrix(5, 2, &rng);
  VectorD p0, p1;
  u.GetParams(&p0);
  u.Update(x, r, SgdOptions());
  u.GetParams(&p1);
  EXPECT_EQ(p0, p1);
}

TEST(Component, WriteReadRoundTrip) {
  for (bool binary : {true, false}) {
    for (const char *line :
         {"<AffineTransform> <InputDim> 4 <OutputDim> 3 <BiasRange> 1",
          "<LinearTransform> <InputDim> 4 <OutputDim> 3",
          "<TimeFreqConvolution> <InputDim> 12 <NumFrames> 2 <PatchBins> 3 "
          "<NumFilters> 2",
          "<Splice> <InputDim> 4 <Offsets> -1,0,2", "<Selu> <InputDim> 4",
          "<GlobalNormalize> <InputDim> 4", "<Softmax> <InputDim> 4"}) {
      GaussRandom rng(7);
      ProtoLine p(line, "test");
      auto c = Component<float>::NewFromProto(&p, -1, &rng);
      std::ostringstream os;
      c->Write(os, binary);
      std::istringstream is(os.str());
      auto c2 = Component<float>::Read(is, binary);
      ASSERT_TRUE(c2 != nullptr) << line;
      std::ostringstream os2;
      c2->Write(os2, binary);
      EXPECT_EQ(os.str(), os2.str()) << line;
      // Text keeps 7 significant digits, so the parameters (and the
      // statistics Info() prints) are exact only in binary.
      if (binary) {
        EXPECT_EQ(c2->Info(), c->Info());
      }
    }
  }
}

TEST(ProtoLine, RejectsUnknownField) {
  GaussRandom rng(1);
  ProtoLine p("<Selu> <InputDim> 3 <Colour> blue", "proto line 2");
  try {
    Component<float>::NewFromProto(&p, -1, &rng);
    FAIL() << "expected an error";
  } catch (const std::exception &e) {
    EXPECT_NE(std::string(e.what()).find("<Colour>"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("proto line 2"), std::string::npos);
  }
}

// ---- corrupt headers: the shared read limit, no int32 overflow --------

std::string ReadError(const std::string &bytes) {
  std::istringstream is(bytes);
  try {
    Component<float>::Read(is, true);
  } catch (const Error &e) {
    return e.what();
  }
  return "";
}

std::string Header(const std::string &type, int32 out, int32 in) {
  std::ostringstream os;
  WriteToken(os, true, type);
  WriteBasicType(os, true, out);
  WriteBasicType(os, true, in);
  return os.str();
}

TEST(ComponentRead, HugeDimensionsAreRefusedBeforeAllocation) {
  std::string e = ReadError(Header("<AffineTransform>", 1000000, 1000000));
  EXPECT_NE(e.find("Reading <AffineTransform> weights: impossible dimensions "
                   "1000000 x 1000000 (1000000000000 elements"),
            std::string::npos)
      << e;
  // Dimensions that fit, weights whose matrix header claims 10^12 entries.
  std::ostringstream os;
  os << Header("<AffineTransform>", 4, 3);
  WriteToken(os, true, "<LearnRateCoef>");
  WriteBasicType(os, true, 1.0f);
  WriteToken(os, true, "<BiasLearnRateCoef>");
  WriteBasicType(os, true, 1.0f);
  WriteToken(os, true, "FM");
  WriteBasicType(os, true, int32(1000000));
  WriteBasicType(os, true, int32(1000000));
  e = ReadError(os.str());
  EXPECT_NE(e.find("Reading FM: impossible dimensions 1000000 x 1000000"),
            std::string::npos)
      << e;
  // A <GlobalNormalize> of 2^31 - 1 dims allocates nothing before its
  // vectors are read (it used to zero 16 GB in its constructor).
  e = ReadError(Header("<GlobalNormalize>", 2147483647, 2147483647));
  EXPECT_NE(e.find("<Mean>"), std::string::npos) << e;
}

TEST(ComponentRead, ConvolutionGeometryThatOverflowsInt32IsRefused) {
  // 65537 x 65536 = 2^32 + 65536, which wrapped in int32 to the input dim.
  std::ostringstream os;
  os << Header("<TimeFreqConvolution>", 65536, 65536);
  for (auto kv : {std::make_pair("<NumFrames>", 65537),
                  std::make_pair("<NumBins>", 65536),
                  std::make_pair("<PatchBins>", 1),
                  std::make_pair("<PatchStep>", 1),
                  std::make_pair("<NumFilters>", 1)}) {
    WriteToken(os, true, kv.first);
    WriteBasicType(os, true, int32(kv.second));
  }
  std::string e = ReadError(os.str());
  EXPECT_NE(e.find("convolution input dim 65536 is not frames x bins = 65537 x "
                   "65536 = 4295032832"),
            std::string::npos)
      << e;
  // Frames x patch bins beyond the limit, the input dim consistent.
  std::ostringstream os2;
  os2 << Header("<TimeFreqConvolution>", 3, 2000000000);
  for (auto kv : {std::make_pair("<NumFrames>", 1000000000),
                  std::make_pair("<NumBins>", 2),
                  std::make_pair("<PatchBins>", 2),
                  std::make_pair("<PatchStep>", 1),
                  std::make_pair("<NumFilters>", 3)}) {
    WriteToken(os2, true, kv.first);
    WriteBasicType(os2, true, int32(kv.second));
  }
  e = ReadError(os2.str());
  EXPECT_NE(e.find("impossible dimensions 3 x 1000000000 x 2"), std::string::npos)
      << e;
}

TEST(ComponentRead, SpliceOutputDimThatOverflowsInt32IsRefused) {
  std::ostringstream os;
  os << Header("<Splice>", 4, 1 << 30);
  WriteIntegerVector(os, true, std::vector<int32>{-1, 0, 1, 2});
  std::string e = ReadError(os.str());
  EXPECT_NE(e.find("does not fit int32"), std::string::npos) << e;
}

}  // namespace
}  // namespace lipkit
