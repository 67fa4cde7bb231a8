// nnet/nnet-nnet-test.cc -- the network container: whole-network gradients
// of softmax + cross-entropy against finite differences, model I/O round
// trips, freezing and editing.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nnet/nnet-nnet.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "base/log.h"
#include "nnet/nnet-loss.h"
#include "nnet/nnet-proto.h"

namespace lipkit {
namespace {

// A miniature of the paper's network: normalisation, splice, convolution
// over time and frequency, SELU layers, a linear bottleneck, softmax.
const char *kProto =
    "<NnetProto>\n"
    "<GlobalNormalize> <InputDim> 6\n"
    "<Splice> <LeftContext> 1 <RightContext> 1\n"
    "<TimeFreqConvolution> <NumFrames> 3 <PatchBins> 3 <NumFilters> 4 "
    "<BiasRange> 0.2\n"
    "<Selu>\n"
    "<AffineTransform> <OutputDim> 7 <BiasRange> 0.2\n"
    "<Selu>\n"
    "<LinearTransform> <OutputDim> 3\n"
    "<AffineTransform> <OutputDim> 5 <BiasRange> 0.2\n"
    "<Softmax>\n"
    "</NnetProto>\n";

template <typename Real>
Nnet<Real> MakeNnet(uint32 seed = 1) {
  Nnet<Real> nnet;
  std::istringstream is(kProto);
  InitNnetFromProto(is, "test-proto", seed, &nnet);
  return nnet;
}

FrameTargets Targets(const std::vector<int32> &ids) {
  FrameTargets t;
  t.ids.resize(ids.size(), 1);
  t.weights.setOnes(ids.size(), 1);
  for (size_t i = 0; i < ids.size(); i++) t.ids(i, 0) = ids[i];
  return t;
}

double Loss(const Nnet<double> &nnet, const MatrixD &x, int32 begin,
            const FrameTargets &t) {
  MatrixD y;
  nnet.Feedforward(x, &y, begin);
  XentStats stats;
  ComputeXent(y, false, t, &stats, static_cast<MatrixD *>(nullptr));
  return stats.loss;
}

TEST(Nnet, ProtoBuildsExpectedShape) {
  Nnet<float> nnet = MakeNnet<float>();
  EXPECT_EQ(nnet.NumComponents(), 9);
  EXPECT_EQ(nnet.InputDim(), 6);
  EXPECT_EQ(nnet.OutputDim(), 5);
  EXPECT_EQ(nnet.FrameLocalBegin(), 2);
  EXPECT_EQ(nnet.DimAt(3), 4 * 4);  // 4 positions x 4 filters
}

// Whole network, softmax + cross-entropy: the update with learning rate 1
// and no momentum subtracts exactly the gradient, which must equal central
// differences of the loss (double precision, relative tolerance 1e-6).
TEST(Nnet, BackpropMatchesFiniteDifferences) {
  Nnet<double> nnet = MakeNnet<double>(3);
  GaussRandom rng(5);
  const int32 frames = 6;
  MatrixD feats(frames, 6);
  for (int32 i = 0; i < feats.size(); i++) feats.data()[i] = rng.Next();
  FrameTargets t = Targets({0, 4, 2, 2, 1, 3});
  const int32 begin = nnet.FrameLocalBegin();
  MatrixD x;
  nnet.Feedforward(feats, &x, 0, begin);

  VectorD p0;
  nnet.GetParams(&p0);
  VectorD numeric(p0.size());
  const double h = 1e-5;
  for (int32 k = 0; k < p0.size(); k++) {
    VectorD p = p0;
    p(k) += h;
    nnet.SetParams(p);
    double fp = Loss(nnet, x, begin, t);
    p(k) -= 2 * h;
    nnet.SetParams(p);
    double fm = Loss(nnet, x, begin, t);
    numeric(k) = (fp - fm) / (2 * h);
  }
  nnet.SetParams(p0);

  const MatrixD &y = nnet.Propagate(x, begin);
  XentStats stats;
  MatrixD diff;
  ComputeXent(y, false, t, &stats, &diff);
  SgdOptions opts;
  opts.learn_rate = 1.0;
  nnet.Backprop(diff, nnet.NumComponents() - 1, opts);
  VectorD p1;
  nnet.GetParams(&p1);
  VectorD analytic = p0 - p1;
  double scale = numeric.cwiseAbs().maxCoeff();
  EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff() / scale, 1e-6);
}

TEST(Nnet, FrozenComponentsStayAndOthersMove) {
  Nnet<double> nnet = MakeNnet<double>(3);
  nnet.SetFrozen(2, true);  // the convolution
  nnet.SetFrozen(6, true);  // the bottleneck
  VectorD before_conv, before_out, after_conv, after_out, tmp;
  auto &conv = dynamic_cast<UpdatableComponent<double> &>(nnet.GetComponent(2));
  auto &out = dynamic_cast<UpdatableComponent<double> &>(nnet.GetComponent(7));
  conv.GetParams(&before_conv);
  out.GetParams(&before_out);
  GaussRandom rng(5);
  MatrixD x(4, 18);
  for (int32 i = 0; i < x.size(); i++) x.data()[i] = rng.Next();
  const MatrixD &y = nnet.Propagate(x, 2);
  XentStats stats;
  MatrixD diff;
  ComputeXent(y, false, Targets({0, 1, 2, 3}), &stats, &diff);
  nnet.Backprop(diff, nnet.NumComponents() - 1, SgdOptions());
  conv.GetParams(&after_conv);
  out.GetParams(&after_out);
  EXPECT_EQ(before_conv, after_conv);
  EXPECT_GT((before_out - after_out).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Nnet, TrainableBeforeSpliceIsRejected) {
  Nnet<float> nnet;
  std::istringstream is(
      "<AffineTransform> <InputDim> 3 <OutputDim> 3\n<Splice> <LeftContext> 1\n");
  EXPECT_THROW(InitNnetFromProto(is, "p", 1, &nnet), Error);
}

TEST(Nnet, ReadWriteRoundTripBinaryAndText) {
  Nnet<float> nnet = MakeNnet<float>(7);
  char dir[] = "/tmp/nnet-test-XXXXXX";
  ASSERT_TRUE(mkdtemp(dir) != nullptr);
  GaussRandom rng(5);
  MatrixF feats(5, 6), y0, y1;
  for (int32 i = 0; i < feats.size(); i++) feats.data()[i] = rng.Next();
  nnet.Feedforward(feats, &y0);
  for (bool binary : {true, false}) {
    std::string path = std::string(dir) + (binary ? "/m.bin" : "/m.txt");
    nnet.Write(path, binary);
    Nnet<float> back;
    back.Read(path);
    back.Feedforward(feats, &y1);
    // Binary is exact; text keeps 7 significant digits.
    EXPECT_LE((y0 - y1).cwiseAbs().maxCoeff(), binary ? 0.0f : 1e-5f);
    EXPECT_EQ(back.NumComponents(), nnet.NumComponents());
    // The second write of what was read is identical.
    std::string path2 = path + ".2";
    back.Write(path2, binary);
    std::ifstream a(path), b(path2);
    std::stringstream sa, sb;
    sa << a.rdbuf();
    sb << b.rdbuf();
    if (binary) {
      EXPECT_EQ(sa.str(), sb.str());
    } else {
      EXPECT_EQ(sa.str().substr(0, 18), "<Nnet> <Version> 1");
    }
    std::remove(path.c_str());
    std::remove(path2.c_str());
  }
  rmdir(dir);
}

TEST(Nnet, ReadRejectsBadVersionAndNamesFile) {
  std::istringstream is("<Nnet> <Version> 9 </Nnet>");
  Nnet<float> nnet;
  EXPECT_THROW(nnet.Read(is, false), Error);
  try {
    nnet.Read("/nonexistent/model.nnet");
    FAIL();
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.nnet"),
              std::string::npos);
  }
}

TEST(Nnet, RemoveAndInsertComponents) {
  Nnet<float> nnet = MakeNnet<float>();
  // Cut after the bottleneck (as the regression model does).
  while (nnet.NumComponents() > 7) nnet.RemoveComponent(nnet.NumComponents() - 1);
  EXPECT_EQ(nnet.OutputDim(), 3);
  GaussRandom rng(1);
  ProtoLine p("<AffineTransform> <OutputDim> 2", "test");
  nnet.AppendComponent(Component<float>::NewFromProto(&p, 3, &rng));
  EXPECT_EQ(nnet.OutputDim(), 2);
  ProtoLine q("<AffineTransform> <OutputDim> 2", "test");
  EXPECT_THROW(nnet.AppendComponent(Component<float>::NewFromProto(&q, 5, &rng)),
               Error);
}

}  // namespace
}  // namespace lipkit
