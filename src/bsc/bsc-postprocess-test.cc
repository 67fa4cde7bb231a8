// bsc/bsc-postprocess-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-postprocess.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "base/log.h"

namespace lipkit {
namespace {

const char *kDir = "tests/data/bsc-postprocess/";  // from the repository root

MatrixF ReadTextMatrix(const std::string &path) {
  std::ifstream is(path);
  EXPECT_TRUE(is.good()) << "missing " << path;
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(is, line)) {
    std::istringstream ls(line);
    std::vector<double> row;
    double v;
    while (ls >> v) row.push_back(v);
    if (!row.empty()) rows.push_back(row);
  }
  MatrixF m(rows.size(), rows.empty() ? 0 : rows[0].size());
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < rows[i].size(); ++j) m(i, j) = rows[i][j];
  return m;
}

// A plain loop: Eigen's vectorised maxCoeff() trips a GCC 12 false
// -Wmaybe-uninitialized warning under -march=native with AVX-512.
float MaxAbsDiff(const MatrixF &a, const MatrixF &b) {
  float d = 0.0f;
  for (int64 i = 0; i < a.size(); ++i)
    d = std::max(d, std::abs(a.data()[i] - b.data()[i]));
  return d;
}

BscNames Speech32() { return BscNames::Read("conf/bsc_names_speech32.txt"); }

MatrixF RunOnline(const BscPostprocessOptions &opts, const VectorD &scales,
                  const MatrixF &in, std::mt19937 *rng, int32 *max_lag) {
  OnlineBscPostprocessor pp(opts, scales);
  MatrixF out(in.rows(), in.cols());
  int64 taken = 0;
  *max_lag = 0;
  std::uniform_int_distribution<int> coin(0, 2);
  VectorF f;
  for (int64 t = 0; t < in.rows(); ++t) {
    pp.AcceptFrame(in.row(t).transpose());
    // Take frames at irregular times: output must not depend on it.
    if (coin(*rng) != 0) {
      while (pp.GetFrame(&f)) out.row(taken++) = f.transpose();
    }
    int64 emitted = taken + pp.NumFramesReady();
    // Bounded delay: frame t - Delay() is out once frame t went in.
    EXPECT_GE(emitted, t + 1 - pp.Delay());
    *max_lag = std::max<int32>(*max_lag, static_cast<int32>(t + 1 - emitted));
  }
  pp.InputFinished();
  while (pp.GetFrame(&f)) out.row(taken++) = f.transpose();
  EXPECT_EQ(taken, in.rows());
  return out;
}

TEST(BscPostprocess, ScalesFollowNames) {
  BscPostprocessOptions opts;
  VectorD s = ComputeBscScales(opts, Speech32());
  ASSERT_EQ(s.size(), 32);
  for (int32 j = 0; j < 32; ++j) {
    double want = (j == 5 || j == 6) ? 1.5 * 2.5 : 1.5;  // funnel, pucker
    EXPECT_DOUBLE_EQ(s(j), want) << j;
  }
  std::string path = ::testing::TempDir() + "/scales.txt";
  {
    std::ofstream os(path);
    os << "# per-coefficient factors\njawOpen 2\nmouthPucker 0.5\n";
  }
  opts.scales_file = path;
  s = ComputeBscScales(opts, Speech32());
  EXPECT_DOUBLE_EQ(s(3), 3.0);
  EXPECT_DOUBLE_EQ(s(6), 1.875);
  {
    std::ofstream os(path);
    os << "jawOpen 2\ntongueOut 1\n";
  }
  try {
    ComputeBscScales(opts, Speech32());
    FAIL() << "no error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("scales.txt:2"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("tongueOut"), std::string::npos);
  }
  opts.scales_file = "";
  opts.extra_scale_names = "mouthPucker,lipPucker";
  EXPECT_THROW(ComputeBscScales(opts, Speech32()), Error);
}

TEST(BscPostprocess, WindowsAndEdgeRepetition) {
  EXPECT_EQ(CenteredWindow(5).back, 2);
  EXPECT_EQ(CenteredWindow(5).ahead, 2);
  EXPECT_EQ(CenteredWindow(60).back, 30);
  EXPECT_EQ(CenteredWindow(60).ahead, 29);
  EXPECT_EQ(TrailingWindow(60).back, 59);
  EXPECT_EQ(TrailingWindow(60).ahead, 0);
  MatrixF x(6, 1);
  x << 9, 1, 5, 2, 8, 0;
  MatrixF m;
  MovingMedian(x, CenteredWindow(5), &m);
  // Edges repeat: frame 0 sees 9 9 9 1 5, frame 5 sees 2 8 0 0 0.
  MatrixF want(6, 1);
  want << 9, 5, 5, 2, 2, 0;
  EXPECT_EQ(m, want);
  MovingMinimum(x, CenteredWindow(3), &m);
  want << 1, 1, 1, 2, 0, 0;
  EXPECT_EQ(m, want);
  MovingMean(x, TrailingWindow(2), &m);
  want << 9, 5, 3, 3.5, 5, 4;
  EXPECT_EQ(m, want);
}

// The paper's defaults (and variations) against scipy.ndimage's filters on
// the same input; tolerance 2e-6 absolute covers scipy's different summing
// order in float64.
TEST(BscPostprocess, MatchesScipyReference) {
  struct Case {
    const char *input, *name;
    int32 median, bias, avg;
    bool centered;
  } cases[] = {
      {"input_150.txt", "default.txt", 5, 60, 60, true},
      {"input_150.txt", "trailing.txt", 5, 60, 60, false},
      {"input_150.txt", "min_only.txt", 5, 60, 1, true},
      {"input_150.txt", "utterance_mean.txt", 5, 60, 0, true},
      {"input_150.txt", "no_bias.txt", 5, 0, 60, true},
      {"input_150.txt", "median7_bias31.txt", 7, 31, 31, true},
      {"input_7.txt", "short_default.txt", 5, 60, 60, true},
  };
  VectorD scales = ComputeBscScales(BscPostprocessOptions(), Speech32());
  for (const Case &c : cases) {
    BscPostprocessOptions opts;
    opts.median_window = c.median;
    opts.bias_window = c.bias;
    opts.bias_average_window = c.avg;
    opts.bias_centered = c.centered;
    MatrixF in = ReadTextMatrix(std::string(kDir) + c.input);
    MatrixF want = ReadTextMatrix(std::string(kDir) + c.name);
    ASSERT_EQ(in.cols(), 32);
    ASSERT_EQ(want.rows(), in.rows());
    MatrixF out;
    PostprocessBsc(opts, scales, in, &out);
    float max_diff = MaxAbsDiff(out, want);
    EXPECT_LE(max_diff, 2e-6) << c.name;
    // The reference is not trivial: the clamp acts.
    EXPECT_GT((want.array() == 0.0f || want.array() == 1.0f).count(), 0)
        << c.name;
  }
}

// Streaming gives exactly the whole-utterance numbers, for every length
// (shorter and longer than the windows) and option mix, with frames taken
// at random times; and its delay is what Delay() says.
TEST(BscPostprocess, OnlineEqualsOfflineExactly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.2f, 1.2f);
  struct Opt {
    int32 median, bias, avg;
    bool centered;
    int32 want_delay;
  } opts_list[] = {
      {5, 60, 60, true, 2 + 29 + 29}, {5, 60, 60, false, 2},
      {5, 60, 1, true, 2 + 29},       {1, 0, 60, true, 0},
      {3, 7, 4, true, 1 + 3 + 1},     {7, 1, 1, false, 3},
  };
  VectorD scales = VectorD::Constant(4, 1.5);
  scales(2) = 3.75;
  for (const Opt &o : opts_list) {
    BscPostprocessOptions opts;
    opts.median_window = o.median;
    opts.bias_window = o.bias;
    opts.bias_average_window = o.avg;
    opts.bias_centered = o.centered;
    for (int64 len : {0, 1, 2, 3, 5, 29, 30, 59, 60, 61, 200}) {
      MatrixF in(len, 4);
      for (int64 i = 0; i < in.size(); ++i) in.data()[i] = u(rng);
      MatrixF offline;
      PostprocessBsc(opts, scales, in, &offline);
      int32 max_lag = 0;
      MatrixF online = RunOnline(opts, scales, in, &rng, &max_lag);
      EXPECT_TRUE(online == offline)
          << "median " << o.median << " bias " << o.bias << " avg " << o.avg
          << " len " << len << " max diff " << MaxAbsDiff(online, offline);
      OnlineBscPostprocessor pp(opts, scales);
      EXPECT_EQ(pp.Delay(), o.want_delay);
      if (len > o.want_delay) {
        EXPECT_EQ(max_lag, o.want_delay);
      }
    }
  }
}

TEST(BscPostprocess, OnlineResetStartsAFreshUtterance) {
  BscPostprocessOptions opts;
  VectorD scales = VectorD::Constant(2, 1.5);
  MatrixF a = MatrixF::Constant(10, 2, 0.9f), b(70, 2);
  for (int64 t = 0; t < 70; ++t) b.row(t) << 0.1f * (t % 7), 0.5f;
  OnlineBscPostprocessor pp(opts, scales);
  VectorF f;
  for (int64 t = 0; t < a.rows(); ++t) pp.AcceptFrame(a.row(t).transpose());
  pp.Reset();
  for (int64 t = 0; t < b.rows(); ++t) pp.AcceptFrame(b.row(t).transpose());
  pp.InputFinished();
  MatrixF want, got(70, 2);
  PostprocessBsc(opts, scales, b, &want);
  int64 n = 0;
  while (pp.GetFrame(&f)) got.row(n++) = f.transpose();
  ASSERT_EQ(n, 70);
  EXPECT_TRUE(got == want);
}

TEST(BscPostprocess, BiasRemovesAConstantFloor) {
  // A curve on a floor of 0.3: with no smoothing and no scaling the floor
  // goes and the shape stays where the window sees the floor.
  BscPostprocessOptions opts;
  opts.median_window = 1;
  opts.global_scale = 1.0f;
  opts.extra_scale_names = "";
  MatrixF x(120, 1);
  for (int64 t = 0; t < 120; ++t)
    x(t, 0) = 0.3f + ((t % 20) < 10 ? 0.05f * (t % 10) : 0.0f);
  MatrixF y;
  PostprocessBsc(opts, VectorD::Ones(1), x, &y);
  for (int64 t = 0; t < 120; ++t)
    EXPECT_NEAR(y(t, 0), x(t, 0) - 0.3f, 1e-6) << t;
  // Constant input becomes exactly zero.
  MatrixF c = MatrixF::Constant(50, 3, 0.42f);
  opts = BscPostprocessOptions();
  PostprocessBsc(opts, VectorD::Constant(3, 1.5), c, &y);
  EXPECT_EQ(MaxAbsDiff(y, MatrixF::Zero(50, 3)), 0.0f);
}

TEST(BscPostprocess, ClampAndScale) {
  BscPostprocessOptions opts;
  opts.median_window = 1;
  opts.bias_window = 0;
  MatrixF x(3, 2);
  x << -0.1f, 0.2f, 0.5f, 0.3f, 0.9f, 0.1f;
  VectorD s(2);
  s << 1.5, 3.75;
  MatrixF y;
  PostprocessBsc(opts, s, x, &y);
  MatrixF want(3, 2);
  want << 0.0f, 0.75f, 0.75f, 1.0f, 1.0f, 0.375f;
  EXPECT_TRUE(y.isApprox(want, 1e-6f)) << y;
  opts.clamp = false;
  PostprocessBsc(opts, s, x, &y);
  EXPECT_NEAR(y(0, 0), -0.15f, 1e-6);
  EXPECT_NEAR(y(1, 1), 1.125f, 1e-6);
}

TEST(BscPostprocess, BadInputAndOptions) {
  BscPostprocessOptions opts;
  MatrixF x = MatrixF::Constant(5, 2, 0.1f), y;
  EXPECT_THROW(PostprocessBsc(opts, VectorD::Ones(3), x, &y), Error);
  x(2, 1) = NAN;
  EXPECT_THROW(PostprocessBsc(opts, VectorD::Ones(2), x, &y), Error);
  opts.median_window = 4;
  EXPECT_THROW(opts.Validate(), Error);
  opts.median_window = 5;
  opts.bias_average_window = 0;
  EXPECT_NO_THROW(opts.Validate());
  EXPECT_THROW(OnlineBscPostprocessor(opts, VectorD::Ones(2)), Error);
  opts.bias_average_window = 60;
  OnlineBscPostprocessor pp(opts, VectorD::Ones(2));
  EXPECT_THROW(pp.AcceptFrame(VectorF::Zero(3)), Error);
}

}  // namespace
}  // namespace lipkit
