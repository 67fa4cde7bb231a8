// face/lip-metrics-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/lip-metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "base/log.h"
#include "face/generic-model.h"

namespace lipkit {

namespace {
const BlendshapeModel &Generic() {
  static BlendshapeModel *m = [] {
    auto *model = new BlendshapeModel;
    std::vector<std::string> names;
    ReadNamesFile("conf/bsc_names_51.txt", &names);
    GenericModelOptions opts;
    opts.grid_spacing = 5.0f;
    MakeGenericModel(names, opts, model);
    return model;
  }();
  return *m;
}

std::vector<int32> DefaultLips(const BlendshapeModel &m) {
  LipMetricsOptions o;
  return SelectLipVertices(m, ParseIndexList(o.lip_landmarks, "lips"), o.lip_depth_mm);
}
}  // namespace

TEST(LipMetrics, LipVerticesAreAroundTheMouth) {
  const BlendshapeModel &m = Generic();
  std::vector<int32> lips = DefaultLips(m);
  ASSERT_GT(lips.size(), 10u);
  int32 jaw = m.ShapeIndex("jawOpen");
  int32 moving = 0;
  for (int32 v : lips) {
    // The generic mouth is centred at y = -42 mm and about 50 mm wide.
    EXPECT_LT(std::abs(m.Neutral()(v, 0)), 30.0f) << v;
    EXPECT_LT(std::abs(m.Neutral()(v, 1) + 42.0f), 15.0f) << v;
    float d = m.Deltas().block(3 * v, jaw, 3, 1).norm();
    moving += d > 1.0f;
  }
  EXPECT_GT(moving, static_cast<int32>(lips.size()) / 3);  // the lower lip follows the jaw
  EXPECT_THROW(SelectLipVertices(m, {48, 49}, 8.0f), Error);        // too few
  EXPECT_THROW(SelectLipVertices(m, {48, 49, 500}, 8.0f), Error);   // out of range
}

TEST(LipMetrics, ErrorAndOpeningOnTheMesh) {
  const BlendshapeModel &m = Generic();
  std::vector<int32> lips = DefaultLips(m);
  int32 up = m.Landmarks()[61], lo = m.Landmarks()[64];
  int32 ns = m.NumShapes(), jaw = m.ShapeIndex("jawOpen");
  MatrixF ref = MatrixF::Zero(3, ns), pred = MatrixF::Zero(3, ns);
  ref(1, jaw) = 0.5f;
  pred(1, jaw) = 0.5f;
  pred(2, jaw) = 0.3f;  // frame 2: ref neutral, prediction opens
  LipFrames f;
  ComputeLipFrames(m, lips, up, lo, ref, pred, &f);
  ASSERT_EQ(f.max_error.size(), 3);
  EXPECT_NEAR(f.max_error(0), 0.0f, 1e-5);
  EXPECT_NEAR(f.max_error(1), 0.0f, 1e-4);
  // Linear model: the error is 0.3 times the largest jawOpen displacement.
  float expect = 0;
  for (int32 v : lips) expect = std::max(expect, 0.3f * m.Deltas().block(3 * v, jaw, 3, 1).norm());
  EXPECT_NEAR(f.max_error(2), expect, 1e-3);
  EXPECT_NEAR(f.opening_ref(0), 0.0f, 1e-4);  // the lips meet at rest
  EXPECT_GT(f.opening_ref(1), 5.0f);
  EXPECT_NEAR(f.opening_ref(1), f.opening_pred(1), 1e-4);
  // The opening is the vertical gap (y is up): jawOpen lowers the lower lip.
  float gap_jaw = m.Deltas()(3 * lo + 1, jaw) - m.Deltas()(3 * up + 1, jaw);
  ASSERT_LT(gap_jaw, -5.0f);
  EXPECT_NEAR(f.opening_pred(2), -0.3f * gap_jaw, 1e-3);
  // mouthClose alone pushes the lips through each other: still 0, closed.
  MatrixF pressed = MatrixF::Zero(1, ns);
  pressed(0, m.ShapeIndex("mouthClose")) = 1.0f;
  ComputeLipFrames(m, lips, up, lo, pressed, pressed, &f);
  EXPECT_EQ(f.opening_ref(0), 0.0f);
  MatrixF bad = pred;
  bad(2, 0) = std::nanf("");
  EXPECT_THROW(ComputeLipFrames(m, lips, up, lo, ref, bad, &f), Error);
  EXPECT_THROW(ComputeLipFrames(m, lips, up, lo, ref, pred.leftCols(10), &f), Error);
  EXPECT_THROW(ComputeLipFrames(m, lips, up, lo, ref, pred.topRows(2), &f), Error);
}

TEST(LipMetrics, ClassifyFrames) {
  // 10 fps: frame t is t/10 s.  Pause [0, 0.6] with margin 0.1 -> frames 1..5;
  // bilabial [0.6, 1.0], core 0.5 -> [0.7, 0.9] -> frames 7..9.
  std::vector<int32> c =
      ClassifyLipFrames({{0.6, 1.0}}, {{0.0, 0.6}}, 12, 10.0, 0.5, 0.1);
  std::vector<int32> want = {0, 2, 2, 2, 2, 2, 0, 1, 1, 1, 0, 0};
  EXPECT_EQ(c, want);
}

TEST(LipMetrics, AccumulatorFigures) {
  LipFrames f;
  f.max_error = VectorF::LinSpaced(4, 1.0f, 4.0f);
  f.opening_ref.resize(4);
  f.opening_ref << 0.0f, 1.0f, 5.0f, 9.0f;
  f.opening_pred = 2.0f * f.opening_ref.array() + 0.5f;  // perfectly correlated
  LipMetricsAccumulator acc;
  acc.Add(f, {1, 1, 2, 0}, 2.0f);
  EXPECT_NEAR(acc.LipVertexError(), 2.5, 1e-9);
  EXPECT_NEAR(acc.OpeningCorrelation(), 1.0, 1e-9);
  // Bilabial frames 0, 1: ref 0, 1 (both closed), pred 0.5, 2.5 (one closed).
  EXPECT_NEAR(acc.BilabialClosureRef(), 1.0, 1e-12);
  EXPECT_NEAR(acc.BilabialClosurePred(), 0.5, 1e-12);
  EXPECT_NEAR(acc.PauseClosurePred(), 0.0, 1e-12);
  // Anti-correlated second utterance pulls the pooled correlation down:
  // reference computed by hand from the 8 pooled pairs.
  LipFrames g = f;
  g.opening_pred = 10.0f - g.opening_ref.array();
  acc.Add(g, {}, 2.0f);
  double r[8] = {0, 1, 5, 9, 0, 1, 5, 9}, p[8] = {0.5, 2.5, 10.5, 18.5, 10, 9, 5, 1};
  double mr = 0, mp = 0;
  for (int i = 0; i < 8; ++i) mr += r[i] / 8, mp += p[i] / 8;
  double sxy = 0, sxx = 0, syy = 0;
  for (int i = 0; i < 8; ++i)
    sxy += (r[i] - mr) * (p[i] - mp), sxx += (r[i] - mr) * (r[i] - mr), syy += (p[i] - mp) * (p[i] - mp);
  EXPECT_NEAR(acc.OpeningCorrelation(), sxy / std::sqrt(sxx * syy), 1e-6);
  LipMetricsAccumulator empty;
  EXPECT_TRUE(std::isnan(empty.OpeningCorrelation()));
  EXPECT_TRUE(std::isnan(empty.BilabialClosurePred()));
}

}  // namespace lipkit
