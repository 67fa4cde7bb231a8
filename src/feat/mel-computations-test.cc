// feat/mel-computations-test.cc -- mel banks, DCT, lifter and the FFT.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/mel-computations.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "base/log.h"

#include "feat/kaldi-sums.h"
#include "feat/real-fft.h"

namespace lipkit {
namespace {

TEST(MelScale, KnownValuesAndInverse) {
  EXPECT_NEAR(MelScale(1000.0f), 1127.0 * std::log(1 + 1000.0 / 700), 1e-3);
  for (float f : {20.0f, 300.0f, 4000.0f, 8000.0f})
    EXPECT_NEAR(InverseMelScale(MelScale(f)), f, 1e-3 * f);
}

TEST(MelBanks, TrianglesCoverTheRange) {
  FrameExtractionOptions fo;
  MelBanksOptions mo(40);
  MelBanks mb(mo, fo);
  ASSERT_EQ(mb.NumBins(), 40);
  for (int b = 0; b < 40; b++) {
    const auto &bin = mb.Bin(b);
    EXPECT_GE(bin.first, 0);
    EXPECT_LE(bin.first + static_cast<int>(bin.second.size()), 256);
    float peak = 0;
    for (float w : bin.second) {
      EXPECT_GT(w, 0.0f);
      EXPECT_LE(w, 1.0f);
      peak = std::max(peak, w);
    }
    EXPECT_GT(peak, 0.5f) << b;  // the centre falls near an FFT bin
    if (b > 0) {
      EXPECT_GT(mb.CenterFreqs()[b], mb.CenterFreqs()[b - 1]);
      EXPECT_GE(bin.first, mb.Bin(b - 1).first);
    }
  }
  // First and last centres: one mel step inside low-freq and Nyquist.
  const float step = (MelScale(8000) - MelScale(20)) / 41;
  EXPECT_NEAR(mb.CenterFreqs()[0], InverseMelScale(MelScale(20) + step), 0.01);
  EXPECT_NEAR(mb.CenterFreqs()[39], InverseMelScale(MelScale(20) + 40 * step), 0.1);
}

TEST(MelBanks, NegativeHighFreqIsOffsetFromNyquist) {
  FrameExtractionOptions fo;
  MelBanksOptions a(23), b(23);
  a.high_freq = -400.0f;
  b.high_freq = 7600.0f;
  MelBanks ma(a, fo), mb(b, fo);
  for (int i = 0; i < 23; i++) {
    EXPECT_EQ(ma.Bin(i).first, mb.Bin(i).first);
    EXPECT_EQ(ma.Bin(i).second, mb.Bin(i).second);
  }
  MelBanksOptions bad(23);
  bad.high_freq = 9000.0f;
  EXPECT_THROW(MelBanks(bad, fo), Error);
  MelBanksOptions too_many(200);
  EXPECT_THROW(MelBanks(too_many, fo), Error);  // empty bins
}

TEST(ComputeDctMatrix, IsOrthonormal) {
  std::vector<float> d = ComputeDctMatrix(23, 23);
  for (int i = 0; i < 23; i++)
    for (int j = 0; j < 23; j++) {
      double s = 0;
      for (int n = 0; n < 23; n++) s += double(d[i * 23 + n]) * d[j * 23 + n];
      EXPECT_NEAR(s, i == j ? 1.0 : 0.0, 1e-6) << i << "," << j;
    }
  std::vector<float> l = ComputeLifterCoeffs(22.0f, 13);
  EXPECT_FLOAT_EQ(l[0], 1.0f);
  EXPECT_NEAR(l[11], 1 + 11 * std::sin(M_PI * 11 / 22), 1e-5);
}

// Both FFT engines against a direct DFT in double precision.
TEST(RealFft, PowerSpectrumMatchesDft) {
  std::mt19937 gen(1);
  std::normal_distribution<float> d(0.0f, 100.0f);
  for (int n : {16, 64, 512, 400, 1102}) {
    for (FftEngine e : {FftEngine::kKaldiSplitRadix, FftEngine::kFftw}) {
      RealFft fft(n, e);
      std::vector<float> x(n);
      for (float &v : x) v = d(gen);
      std::copy(x.begin(), x.end(), fft.Input());
      std::vector<float> p(n / 2 + 1);
      fft.PowerSpectrum(p.data());
      double total = 0;
      for (float v : x) total += double(v) * v;
      for (int k = 0; k <= n / 2; k++) {
        double re = 0, im = 0;
        for (int m = 0; m < n; m++) {
          re += x[m] * std::cos(2 * M_PI * k * m / n);
          im -= x[m] * std::sin(2 * M_PI * k * m / n);
        }
        // Float rounding relative to the frame's energy times n.
        EXPECT_NEAR(p[k], re * re + im * im, 1e-5 * total * n) << n << " " << k;
      }
    }
  }
  EXPECT_THROW(RealFft(401), Error);
}

TEST(KaldiSums, AgreeWithDoubleSums) {
  std::mt19937 gen(2);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int n : {1, 5, 31, 32, 33, 100, 400}) {
    std::vector<float> x(n), y(n);
    for (int i = 0; i < n; i++) { x[i] = u(gen); y[i] = u(gen); }
    double dot = 0, sum = 0;
    for (int i = 0; i < n; i++) { dot += double(x[i]) * y[i]; sum += x[i]; }
    EXPECT_NEAR(KaldiDot(x.data(), y.data(), n), dot, 1e-5);
    EXPECT_NEAR(KaldiSum(x.data(), n), sum, 1e-5);
  }
  std::vector<float> a(13 * 23), v(23), out(13);
  for (float &f : a) f = u(gen);
  for (float &f : v) f = u(gen);
  KaldiMatVec(a.data(), 13, 23, v.data(), out.data());
  for (int r = 0; r < 13; r++) {
    double s = 0;
    for (int c = 0; c < 23; c++) s += double(a[r * 23 + c]) * v[c];
    EXPECT_NEAR(out[r], s, 1e-5);
  }
}

}  // namespace
}  // namespace lipkit
