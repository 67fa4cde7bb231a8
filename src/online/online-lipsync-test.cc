// online/online-lipsync-test.cc -- the online pipeline against the offline
// one (compute-lmfb | nnet-forward | bsc-postprocess --bias-centered=false)
// for many ways of cutting the input and several sample rates.  Tolerance:
// 1e-5 absolute on the coefficients (the bound; the differences
// seen are float rounding of products over other numbers of rows, ~3e-7).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "online/online-lipsync.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "base/log.h"
#include "feat/feature-common.h"
#include "feat/resample.h"
#include "nnet/nnet-proto.h"

namespace lipkit {
namespace {

std::vector<float> TestSignal(double rate, double seconds, uint32 seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<float> noise(0.0f, 300.0f);
  const int64 n = static_cast<int64>(rate * seconds);
  std::vector<float> x(n);
  for (int64 i = 0; i < n; ++i) {
    const double t = i / rate;
    // Bursts of a 'vowel' (two harmonics) with noise, and pauses.
    const double env = std::sin(2 * M_PI * 1.3 * t) > -0.2 ? 1.0 : 0.05;
    x[i] = static_cast<float>(env * (4000 * std::sin(2 * M_PI * 220 * t) +
                                     2000 * std::sin(2 * M_PI * 1100 * t)) +
                              noise(gen));
  }
  return x;
}

// A tiny regressor directory: 20 mel bins at 60 fps, a convolution over a
// splice of -4..3, a second splice after the bottleneck (as nnet-regress
// --context makes), 4 outputs named as ARKit shapes.
std::string MakeRegressorDir(bool second_splice, const std::string &pp) {
  char tmpl[] = "/tmp/online-lipsync-test.XXXXXX";
  if (!mkdtemp(tmpl)) std::abort();
  const std::string dir = tmpl;
  std::ostringstream proto;
  proto << "<GlobalNormalize> <InputDim> 20\n"
        << "<Splice> <Offsets> -4,-3,-2,-1,0,1,2,3\n"
        << "<TimeFreqConvolution> <NumFrames> 8 <PatchBins> 5 <PatchStep> 3 "
           "<NumFilters> 6\n"
        << "<Selu>\n<AffineTransform> <OutputDim> 24\n<Selu>\n"
        << "<LinearTransform> <OutputDim> 12\n";
  const char *head = "<AffineTransform> <OutputDim> 4 <BiasRange> 0.2\n";
  if (!second_splice) proto << head;
  std::istringstream is(proto.str());
  Nnet<BaseFloat> nnet;
  InitNnetFromProto(is, "test", 3, &nnet);
  {  // normalise the input as nnet-init --norm-feats does
    FbankOptions fo;
    fo.mel_opts.num_bins = 20;
    fo.frame_opts.frame_rate = 60;
    fo.frame_opts.window_type = "hamming";
    fo.frame_opts.dither = 0;
    FbankComputer fbank(fo);
    StreamingFeatureExtractor extractor(&fbank);
    const std::vector<float> x = TestSignal(16000, 2.0, 99);
    MatrixF feats;
    extractor.Compute(x.data(), x.size(), &feats);
    const MatrixD f = feats.cast<double>();
    VectorD sum = f.colwise().sum().transpose(),
            sum_sq = f.array().square().matrix().colwise().sum().transpose();
    auto *norm = dynamic_cast<GlobalNormalize<BaseFloat> *>(&nnet.GetComponent(0));
    norm->SetFromStats(sum, sum_sq, f.rows());
  }
  if (second_splice) {  // frozen below it, as nnet-regress --context does
    for (int32 c : {2, 4, 6}) nnet.SetFrozen(c, true);
    std::istringstream is2(std::string("<Splice> <InputDim> 12 <Offsets> -6,-2,0,2,5\n") + head);
    Nnet<BaseFloat> top;
    InitNnetFromProto(is2, "test-head", 4, &top);
    nnet.AppendNnet(top);
  }
  nnet.Write(dir + "/final.nnet", true);
  std::ofstream(dir + "/fbank.conf")
      << "--num-mel-bins=20\n--frame-rate=60\n--window-type=hamming\n"
         "--dither=0\n";
  std::ofstream(dir + "/target_names.txt")
      << "jawOpen\nmouthClose\nmouthFunnel\nmouthPucker\n";
  if (!pp.empty()) std::ofstream(dir + "/postprocess.conf") << pp;
  return dir;
}

// The offline pipe on a whole signal.
MatrixF Offline(const LipSyncModel &model, const std::vector<float> &x,
                double rate) {
  std::vector<float> wave = x;
  const float fs = model.GetFbankOptions().frame_opts.samp_freq;
  if (rate != fs) wave = Resample(x.data(), x.size(), rate, fs);
  FbankComputer fbank(model.GetFbankOptions());
  StreamingFeatureExtractor extractor(&fbank);
  MatrixF feats, out;
  extractor.Compute(wave.data(), wave.size(), &feats);
  model.GetNnet().Feedforward(feats, &out);
  if (!model.Postprocess()) return out;
  MatrixF pp;
  PostprocessBsc(model.GetPostprocessOptions(), model.Scales(), out, &pp);
  return pp;
}

// The online object fed in pieces of the sizes `next()` gives.
template <typename Next>
MatrixF Online(const LipSyncModel &model, const std::vector<float> &x,
               double rate, Next next) {
  OnlineLipSync ol(&model);
  MatrixF out(0, ol.Dim());
  int64 pos = 0, taken = 0;
  VectorF frame;
  auto take = [&]() {
    for (; taken < ol.NumFramesReady(); ++taken) {
      ol.GetFrame(taken, &frame);
      out.conservativeResize(taken + 1, ol.Dim());
      out.row(taken) = frame.transpose();
    }
    ol.DiscardFramesBefore(taken);
  };
  while (pos < static_cast<int64>(x.size())) {
    const int64 n = std::min<int64>(next(), x.size() - pos);
    ol.AcceptWaveform(rate, x.data() + pos, n);
    pos += n;
    take();
  }
  ol.InputFinished();
  take();
  return out;
}

double MaxDiff(const MatrixF &a, const MatrixF &b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return 1e30;
  EXPECT_GT(b.cwiseAbs().maxCoeff(), 0.05);  // the outputs are not all 0
  EXPECT_LT(b.cwiseAbs().maxCoeff(), 20);
  return (a - b).cwiseAbs().maxCoeff();
}

const char *kPp =
    "--median-window=5\n--bias-window=30\n--bias-average-window=20\n"
    "--global-scale=1.5\n--extra-scale=2\n--clamp=false\n";

TEST(OnlineLipSync, EqualsOfflineForAnyCutAndRate) {
  for (bool second_splice : {false, true}) {
    const std::string dir = MakeRegressorDir(second_splice, kPp);
    OnlineLipSyncOptions opts;
    LipSyncModel model(dir, opts);
    for (double rate : {8000.0, 16000.0, 44100.0, 48000.0}) {
      const std::vector<float> x = TestSignal(rate, 1.7, 5);
      const MatrixF ref = Offline(model, x, rate);
      ASSERT_GT(ref.rows(), 90);
      std::mt19937 gen(11);
      std::uniform_int_distribution<int64> rnd(1, static_cast<int64>(rate / 20));
      const int64 ms10 = static_cast<int64>(rate / 100), ms160 = ms10 * 16;
      // One sample at a time only at 8 kHz (it is slow, not different).
      if (rate == 8000.0)
        EXPECT_LT(MaxDiff(Online(model, x, rate, [] { return int64(1); }), ref), 1e-5)
            << "1 sample, " << rate;
      EXPECT_LT(MaxDiff(Online(model, x, rate, [&] { return ms10; }), ref), 1e-5)
          << "10 ms, " << rate << " Hz, second splice " << second_splice;
      EXPECT_LT(MaxDiff(Online(model, x, rate, [&] { return ms160; }), ref), 1e-5)
          << "160 ms, " << rate;
      EXPECT_LT(MaxDiff(Online(model, x, rate, [&] { return rnd(gen); }), ref), 1e-5)
          << "random pieces, " << rate;
      EXPECT_LT(MaxDiff(Online(model, x, rate, [&] { return int64(x.size()); }), ref), 1e-5)
          << "one piece, " << rate;
    }
  }
}

TEST(OnlineLipSync, RawOutputAndDelays) {
  const std::string dir = MakeRegressorDir(true, kPp);
  OnlineLipSyncOptions raw;
  raw.postprocess = false;
  LipSyncModel model(dir, raw);
  OnlineLipSync ol(&model);
  EXPECT_EQ(ol.NetworkRightContext(), 3 + 5);
  EXPECT_EQ(ol.PostprocessDelay(), 0);
  EXPECT_NEAR(ol.LookAheadMs(), 1000.0 * 8 / 60 + 25, 1e-9);
  const std::vector<float> x = TestSignal(16000, 1.0, 2);
  EXPECT_LT(MaxDiff(Online(model, x, 16000, [] { return int64(160); }),
                    Offline(model, x, 16000)), 1e-5);
  OnlineLipSyncOptions pp;  // causal bias: the median's 2 frames only
  LipSyncModel model2(dir, pp);
  OnlineLipSync ol2(&model2);
  EXPECT_EQ(ol2.PostprocessDelay(), 2);
  EXPECT_EQ(ol2.DelayFrames(), 10);
}

TEST(OnlineLipSync, FramesComeOutWithTheStatedDelay) {
  const std::string dir = MakeRegressorDir(false, kPp);
  LipSyncModel model(dir, OnlineLipSyncOptions());
  OnlineLipSync ol(&model);
  const std::vector<float> x = TestSignal(16000, 2.0, 3);
  const FrameGeometry geom(model.GetFbankOptions().frame_opts);
  int64 pos = 0;
  while (pos < static_cast<int64>(x.size())) {
    ol.AcceptWaveform(16000, x.data() + pos, 160);
    pos += 160;
    // Every frame whose look-ahead has arrived is out, and no other.
    const int64 feats = geom.NumFrames(pos);
    EXPECT_EQ(ol.NumFramesReady(), std::max<int64>(0, feats - ol.DelayFrames()));
  }
}

TEST(OnlineLipSync, FramesPerChunkSameNumbersBoundedDelay) {
  const std::string dir = MakeRegressorDir(true, kPp);
  OnlineLipSyncOptions opts;
  opts.frames_per_chunk = 4;
  LipSyncModel model(dir, opts), one(dir, OnlineLipSyncOptions());
  const std::vector<float> x = TestSignal(16000, 1.5, 8);
  EXPECT_LT(MaxDiff(Online(model, x, 16000, [] { return int64(160); }),
                    Offline(one, x, 16000)), 1e-5);
  OnlineLipSync ol(&model);
  EXPECT_EQ(ol.DelayFrames(), OnlineLipSync(&one).DelayFrames() + 3);
  const FrameGeometry geom(model.GetFbankOptions().frame_opts);
  for (int64 pos = 0; pos + 160 <= static_cast<int64>(x.size()); pos += 160) {
    ol.AcceptWaveform(16000, x.data() + pos, 160);
    const int64 feats = geom.NumFrames(pos + 160);
    EXPECT_GE(ol.NumFramesReady(), std::max<int64>(0, feats - ol.DelayFrames()));
  }
  opts.frames_per_chunk = 0;
  EXPECT_THROW(LipSyncModel(dir, opts), Error);
}

TEST(OnlineLipSync, ErrorsNameTheProblem) {
  const std::string dir = MakeRegressorDir(false, "");
  LipSyncModel model(dir, OnlineLipSyncOptions());
  OnlineLipSync ol(&model);
  std::vector<float> x = TestSignal(16000, 0.2, 1);
  ol.AcceptWaveform(16000, x.data(), 100);
  EXPECT_THROW(ol.AcceptWaveform(8000, x.data(), 100), Error);  // rate changed
  x[5] = NAN;
  EXPECT_THROW(ol.AcceptWaveform(16000, x.data(), 100), Error);
  ol.InputFinished();
  EXPECT_THROW(ol.AcceptWaveform(16000, x.data(), 10), Error);
  ol.Reset();
  x[5] = 0;
  ol.AcceptWaveform(16000, x.data(), x.size());
  ol.InputFinished();
  EXPECT_GT(ol.NumFramesReady(), 5);
  VectorF f;
  EXPECT_THROW(ol.GetFrame(ol.NumFramesReady(), &f), Error);
  EXPECT_THROW(LipSyncModel("/nonexistent-dir", OnlineLipSyncOptions()), Error);
  std::ofstream(dir + "/postprocess.conf") << "--bias-window=10\n--bias-average-window=0\n";
  EXPECT_THROW(LipSyncModel(dir, OnlineLipSyncOptions()), Error);
}

TEST(OnlineFbank, NoSnipEdgesMatchesOfflineAtTheEnd) {
  FbankOptions opts;
  opts.frame_opts.snip_edges = false;
  opts.frame_opts.dither = 1.0f;  // the dither sequence must also agree
  opts.frame_opts.frame_rate = 60;
  opts.mel_opts.num_bins = 15;
  const std::vector<float> x = TestSignal(16000, 0.9, 4);
  FbankComputer fbank(opts);
  StreamingFeatureExtractor extractor(&fbank);
  MatrixF ref;
  extractor.Compute(x.data(), x.size(), &ref);
  for (int64 piece : {int64(1), int64(37), int64(160), int64(100000)}) {
    OnlineFbank online(opts);
    for (int64 pos = 0; pos < static_cast<int64>(x.size()); pos += piece)
      online.AcceptWaveform(16000, x.data() + pos,
                            std::min<int64>(piece, x.size() - pos));
    online.InputFinished();
    MatrixF got;
    online.GetFrames(0, online.NumFramesReady(), &got);
    ASSERT_EQ(got.rows(), ref.rows()) << piece;
    EXPECT_EQ((got - ref).cwiseAbs().maxCoeff(), 0.0f) << piece;
  }
}

}  // namespace
}  // namespace lipkit
