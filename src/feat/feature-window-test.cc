// feat/feature-window-test.cc -- window functions, frame arithmetic and
// the streaming extractor.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/feature-window.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "base/log.h"

#include "feat/feature-common.h"
#include "feat/feature-fbank.h"

namespace lipkit {
namespace {

FrameExtractionOptions Opts(const std::string &window) {
  FrameExtractionOptions o;
  o.window_type = window;
  o.dither = 0.0f;
  return o;
}

TEST(MakeWindowFunction, KnownValues) {
  const int n = 400;
  const double a = 2 * M_PI / (n - 1);
  for (const char *type : {"povey", "hamming", "hanning", "rectangular", "sine", "blackman"}) {
    std::vector<float> w = MakeWindowFunction(Opts(type));
    ASSERT_EQ(w.size(), 400u) << type;
    for (int i = 0; i < n; i += 37) {
      double want;
      std::string t = type;
      if (t == "povey") want = std::pow(0.5 - 0.5 * std::cos(a * i), 0.85);
      else if (t == "hamming") want = 0.54 - 0.46 * std::cos(a * i);
      else if (t == "hanning") want = 0.5 - 0.5 * std::cos(a * i);
      else if (t == "rectangular") want = 1.0;
      else if (t == "sine") want = std::sin(0.5 * a * i);
      else want = 0.42 - 0.5 * std::cos(a * i) + 0.08 * std::cos(2 * a * i);
      EXPECT_NEAR(w[i], want, 1e-7) << type << " " << i;
    }
    // Symmetric windows.
    for (int i = 0; i < n; i++) EXPECT_NEAR(w[i], w[n - 1 - i], 1e-6) << type;
  }
  EXPECT_NEAR(MakeWindowFunction(Opts("hamming"))[0], 0.08f, 1e-7);
  EXPECT_EQ(MakeWindowFunction(Opts("povey"))[0], 0.0f);
}

TEST(FrameExtractionOptions, TruncatesLikeKaldi) {
  FrameExtractionOptions o;
  EXPECT_EQ(o.WindowSize(), 400);
  EXPECT_EQ(o.WindowShift(), 160);
  EXPECT_EQ(o.PaddedWindowSize(), 512);
  o.frame_shift_ms = 16.667f;
  EXPECT_EQ(o.WindowShift(), 266);  // 60.15 frames per second
  o.samp_freq = 44100;
  EXPECT_EQ(o.WindowSize(), 1102);
  EXPECT_EQ(o.PaddedWindowSize(), 2048);
  o.round_to_power_of_two = false;
  EXPECT_EQ(o.PaddedWindowSize(), 1102);
  o.window_type = "kaiser";
  EXPECT_THROW(o.Validate(), Error);
}

TEST(FrameGeometry, KaldiFrameCounts) {
  FrameExtractionOptions o;
  FrameGeometry snip(o);
  EXPECT_EQ(snip.NumFrames(0), 0);
  EXPECT_EQ(snip.NumFrames(399), 0);
  EXPECT_EQ(snip.NumFrames(400), 1);
  EXPECT_EQ(snip.NumFrames(559), 1);
  EXPECT_EQ(snip.NumFrames(560), 2);
  EXPECT_EQ(snip.NumFrames(59025), 367);  // espeak_01, as Kaldi
  EXPECT_EQ(snip.FrameStart(3), 480);
  o.snip_edges = false;
  FrameGeometry full(o);
  EXPECT_EQ(full.NumFrames(59025), (59025 + 80) / 160);
  EXPECT_EQ(full.NumFrames(79), 0);
  EXPECT_EQ(full.NumFrames(80), 1);
  EXPECT_EQ(full.FrameStart(0), 80 - 200);
  EXPECT_EQ(full.FrameStart(2), 400 - 200);
}

TEST(FrameGeometry, ExactFrameRate) {
  FrameExtractionOptions o;
  o.frame_rate = 60.0f;
  FrameGeometry g(o);
  // Frame t starts at round(t * 16000 / 60) = round(800 t / 3).
  for (int64 t = 0; t < 100000; t += 7)
    ASSERT_EQ(g.FrameStart(t), (2 * t * 16000 + 60) / 120) << t;
  EXPECT_EQ(g.FrameStart(1), 267);
  EXPECT_EQ(g.FrameStart(2), 533);
  EXPECT_EQ(g.FrameStart(3), 800);
  // No drift: an hour of audio has exactly 60 * 3600 frame periods.
  EXPECT_EQ(g.FrameStart(216000), 57600000);
  // Counts: frames that fit.
  for (int64 n : {0, 399, 400, 666, 667, 668, 59025, 9600000}) {
    int64 want = 0;
    while (n >= 400 && g.FrameStart(want) + 400 <= n) want++;
    EXPECT_EQ(g.NumFrames(n), want) << n;
  }
  o.snip_edges = false;
  FrameGeometry c(o);
  EXPECT_EQ(c.NumFrames(16000), 60);
  EXPECT_EQ(c.NumFrames(16000 * 3600), 216000);
  EXPECT_EQ(c.FrameStart(0), 133 - 200);  // centred on half a period
  // 44.1 kHz at 60 fps: 735 samples per frame, exactly.
  o.samp_freq = 44100;
  o.snip_edges = true;
  FrameGeometry h(o);
  EXPECT_EQ(h.FrameStart(5), 3675);
}

TEST(ProcessWindow, DcRemovalPreemphasisAndWindow) {
  FrameExtractionOptions o = Opts("rectangular");
  std::vector<float> w = MakeWindowFunction(o);
  std::vector<float> x(400, 5.0f);
  float energy;
  ProcessWindow(o, w, nullptr, x.data(), &energy);
  for (float v : x) EXPECT_EQ(v, 0.0f);
  EXPECT_NEAR(energy, std::log(std::numeric_limits<float>::epsilon()), 1e-6);
  o.remove_dc_offset = false;
  std::vector<float> y(400);
  for (int i = 0; i < 400; i++) y[i] = i;
  ProcessWindow(o, w, nullptr, y.data(), nullptr);
  EXPECT_NEAR(y[0], 0.0f, 1e-6);
  EXPECT_NEAR(y[10], 10 - 0.97f * 9, 1e-4);
}

TEST(DitherNoise, SeededAndRepeatable) {
  DitherNoise a(5), b(5), c(6);
  std::vector<float> x(1000, 0.0f), y(1000, 0.0f), z(1000, 0.0f);
  a.Add(1.0f, x.data(), 1000);
  b.Add(1.0f, y.data(), 1000);
  c.Add(1.0f, z.data(), 1000);
  EXPECT_EQ(x, y);
  EXPECT_NE(x, z);
  double s = 0, s2 = 0;
  for (float v : x) { s += v; s2 += v * v; }
  EXPECT_NEAR(s / 1000, 0.0, 0.1);
  EXPECT_NEAR(s2 / 1000, 1.0, 0.15);
}

// The streaming extractor must give the same frames whatever the block
// size, including frames that reflect at both ends.
TEST(StreamingFeatureExtractor, BlockSizeDoesNotChangeFeatures) {
  std::mt19937 gen(3);
  std::normal_distribution<float> d(0.0f, 1000.0f);
  for (bool snip : {true, false}) {
    for (float rate : {0.0f, 60.0f}) {
      FbankOptions fo;
      fo.frame_opts.dither = 0.0f;
      fo.frame_opts.snip_edges = snip;
      fo.frame_opts.frame_rate = rate;
      for (int64 n : {100, 401, 1000, 50000}) {
        std::vector<float> x(n);
        for (float &v : x) v = std::round(d(gen));
        FbankComputer f1(fo), f2(fo);
        StreamingFeatureExtractor whole(&f1, 1 << 20), small(&f2, 7);
        MatrixF a, b;
        whole.Compute(x.data(), n, &a);
        small.Compute(x.data(), n, &b);
        ASSERT_EQ(a.rows(), b.rows());
        ASSERT_EQ(a.rows(), FrameGeometry(fo.frame_opts).NumFrames(n));
        if (a.rows() > 0) {
          EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0f);
        }
      }
    }
  }
}

}  // namespace
}  // namespace lipkit
