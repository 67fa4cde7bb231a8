// feat/voice-activity-detection-test.cc -- Kaldi's energy VAD on hand-worked
// examples (exact: the decisions are thresholds on given numbers), and on
// Kaldi's MFCCs of real speech (tests/data/kaldi/mfcc13.ark).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/voice-activity-detection.h"

#include <gtest/gtest.h>

#include <limits>

#include "base/log.h"
#include "matrix/table-types.h"

namespace lipkit {
namespace {

MatrixF EnergyColumn(const std::vector<float> &e) {
  MatrixF m(e.size(), 3);
  m.setConstant(-7.0f);  // other columns do not matter
  for (size_t t = 0; t < e.size(); ++t) m(t, 0) = e[t];
  return m;
}

std::vector<float> ToStd(const VectorF &v) {
  return std::vector<float>(v.data(), v.data() + v.size());
}

TEST(ComputeVadEnergy, AbsoluteThresholdWithoutContext) {
  VadEnergyOptions o;
  o.vad_energy_mean_scale = 0.0f;
  o.vad_energy_threshold = 5.0f;
  VectorF v;
  // 5.0 itself is not above the threshold.
  ComputeVadEnergy(o, EnergyColumn({1, 6, 5, 5.01f, 20}), &v);
  EXPECT_EQ(ToStd(v), (std::vector<float>{0, 1, 0, 1, 1}));
}

TEST(ComputeVadEnergy, ThresholdFollowsTheMeanLogEnergy) {
  VadEnergyOptions o;  // threshold 5 + 0.5 * mean
  // mean = 10, threshold 5 + 0.5 * 10 = 10.
  std::vector<float> e = {0, 11, 9, 20, 10};
  VectorF v, w;
  ComputeVadEnergy(o, EnergyColumn(e), &v);
  EXPECT_EQ(ToStd(v), (std::vector<float>{0, 1, 0, 1, 0}));
  // Adding 10 to every log energy moves the threshold by half of it, to 15.
  for (float &x : e) x += 10.0f;
  ComputeVadEnergy(o, EnergyColumn(e), &w);
  EXPECT_EQ(ToStd(w), (std::vector<float>{0, 1, 1, 1, 1}));
}

TEST(ComputeVadEnergy, ContextVotesWithTruncatedWindowsAtTheEdges) {
  VadEnergyOptions o;
  o.vad_energy_mean_scale = 0.0f;
  o.vad_energy_threshold = 0.0f;
  o.vad_frames_context = 1;
  o.vad_proportion_threshold = 0.6f;
  VectorF v;
  // above: 1 0 1 1 0 0 1
  // t=0: window {0,1}: 1/2 < 1.2 -> 0;  t=1: {0,1,2}: 2/3 >= 1.8 -> 1
  // t=2: {1,2,3}: 2 >= 1.8 -> 1; t=3: {2,3,4}: 2 -> 1; t=4: {3,4,5}: 1 -> 0
  // t=5: {4,5,6}: 1 -> 0; t=6: {5,6}: 1 < 1.2 -> 0
  ComputeVadEnergy(o, EnergyColumn({1, -1, 1, 1, -1, -1, 1}), &v);
  EXPECT_EQ(ToStd(v), (std::vector<float>{0, 1, 1, 1, 0, 0, 0}));
}

TEST(ComputeVadEnergy, EmptyInputAndBadInput) {
  VadEnergyOptions o;
  VectorF v(3);
  ComputeVadEnergy(o, MatrixF(0, 13), &v);
  EXPECT_EQ(v.size(), 0);
  MatrixF m = EnergyColumn({1, 2, 3});
  m(1, 0) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(ComputeVadEnergy(o, m, &v), Error);
  o.vad_proportion_threshold = 1.0f;
  EXPECT_THROW(o.Validate(), Error);
  o.vad_proportion_threshold = 0.5f;
  o.vad_energy_mean_scale = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(o.Validate(), Error);
}

TEST(ComputeVadEnergy, RealSpeechHasVoicedAndUnvoicedFrames) {
  // Kaldi's MFCCs (c0 = log energy) of read speech with leading silence.
  SequentialBaseFloatMatrixReader r("ark:tests/data/kaldi/mfcc13.ark");
  ASSERT_FALSE(r.Done());
  VadEnergyOptions o;
  VectorF v;
  ComputeVadEnergy(o, r.Value(), &v);
  ASSERT_EQ(v.size(), r.Value().rows());
  const double share = v.cast<double>().mean();
  EXPECT_GT(share, 0.2);
  EXPECT_LT(share, 0.95);
  // Every voiced frame is louder than every frame that is unvoiced with
  // no context: the decision is a single threshold.
  float min_voiced = 1e30f, max_unvoiced = -1e30f;
  for (Eigen::Index t = 0; t < v.size(); ++t) {
    if (v(t) > 0) min_voiced = std::min(min_voiced, r.Value()(t, 0));
    else max_unvoiced = std::max(max_unvoiced, r.Value()(t, 0));
  }
  EXPECT_GT(min_voiced, max_unvoiced);
}

}  // namespace
// Posteriors over 3 pdfs, pdf 0 the only silence one.
MatrixF Posteriors(const std::vector<float> &sil) {
  MatrixF m(sil.size(), 3);
  for (size_t t = 0; t < sil.size(); ++t) {
    m(t, 0) = sil[t];
    m(t, 1) = 0.75f * (1.0f - sil[t]);
    m(t, 2) = 0.25f * (1.0f - sil[t]);
  }
  return m;
}

TEST(ComputeVadPosteriors, ThresholdOnTheWindowedSilenceMass) {
  const std::vector<bool> is_sil = {true, false, false};
  const MatrixF post = Posteriors({1, 1, 0.9f, 0.2f, 0, 0, 0.6f, 0, 0, 1, 1});
  VadPosteriorOptions opts;
  opts.window = 1;
  VectorF voiced, mass;
  ComputeVadPosteriors(opts, post, is_sil, &voiced, &mass);
  std::vector<float> want = {0, 0, 0, 1, 1, 1, 0, 1, 1, 0, 0};
  ASSERT_EQ(voiced.size(), 11);
  for (int t = 0; t < 11; ++t) EXPECT_EQ(voiced(t), want[t]) << t;
  EXPECT_FLOAT_EQ(mass(2), 0.9f);
  // A window of 3 averages the isolated 0.6 away ((0 + 0.6 + 0) / 3) and
  // keeps the ends' means over the frames there are ((1 + 1) / 2).
  opts.window = 3;
  ComputeVadPosteriors(opts, post, is_sil, &voiced, &mass);
  want = {0, 0, 0, 1, 1, 1, 1, 1, 1, 0, 0};
  for (int t = 0; t < 11; ++t) EXPECT_EQ(voiced(t), want[t]) << t;
  EXPECT_NEAR(mass(6), 0.2f, 1e-6);
  EXPECT_NEAR(mass(0), 1.0f, 1e-6);
  EXPECT_NEAR(mass(3), (0.9f + 0.2f + 0.0f) / 3, 1e-6);
  opts.silence_threshold = 0.95f;  // only frames 0, 1, 10 reach it
  ComputeVadPosteriors(opts, post, is_sil, &voiced);
  EXPECT_EQ(voiced.sum(), 8.0f);
  // Dilation by 2 widens each unvoiced run on both sides, within the
  // utterance: frames 0-1 and 10 become 0-3 and 8-10.
  opts.dilate = 2;
  ComputeVadPosteriors(opts, post, is_sil, &voiced);
  want = {0, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0};
  for (int t = 0; t < 11; ++t) EXPECT_EQ(voiced(t), want[t]) << t;
}

TEST(ComputeVadPosteriors, RejectsWhatIsNotAPosteriorMatrix) {
  VadPosteriorOptions opts;
  VectorF voiced;
  MatrixF post = Posteriors({1, 0, 0});
  EXPECT_THROW(ComputeVadPosteriors(opts, post, {true, false}, &voiced), Error);
  post(1, 2) = -2.3f;  // a log-posterior
  EXPECT_THROW(ComputeVadPosteriors(opts, post, {true, false, false}, &voiced),
               Error);
  post(1, 2) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(ComputeVadPosteriors(opts, post, {true, false, false}, &voiced),
               Error);
  opts.window = 4;
  EXPECT_THROW(opts.Validate(), Error);
  opts.window = 5;
  opts.silence_threshold = 1.0f;
  EXPECT_THROW(opts.Validate(), Error);
}

}  // namespace lipkit
