// face/generic-model-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/generic-model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "base/log.h"

namespace lipkit {

namespace {
const BlendshapeModel &Generic() {
  static BlendshapeModel *m = [] {
    auto *model = new BlendshapeModel;
    std::vector<std::string> names;
    ReadNamesFile("conf/bsc_names_51.txt", &names);
    MakeGenericModel(names, GenericModelOptions(), model);
    return model;
  }();
  return *m;
}
double MaxDisplacement(const BlendshapeModel &m, int32 k, int32 i) {
  const MatrixF &b = m.Deltas();
  return std::sqrt(b(3 * i, k) * b(3 * i, k) + b(3 * i + 1, k) * b(3 * i + 1, k) +
                   b(3 * i + 2, k) * b(3 * i + 2, k));
}
}  // namespace

TEST(GenericModel, HasTheArkitShapesAndValidMesh) {
  const BlendshapeModel &m = Generic();
  EXPECT_EQ(m.NumShapes(), 51);
  EXPECT_EQ(m.Names()[0], "eyeBlinkLeft");
  EXPECT_EQ(m.Names()[50], "noseSneerRight");
  EXPECT_EQ(m.NumLandmarks(), 78);
  EXPECT_GT(m.NumVertices(), 2000);
  EXPECT_LT(m.NumVertices(), 6000);
  m.Check();
  // Every shape moves part of the face by at least 2 mm.
  for (int32 k = 0; k < m.NumShapes(); ++k) {
    double mx = 0;
    for (int32 i = 0; i < m.NumVertices(); ++i) mx = std::max(mx, MaxDisplacement(m, k, i));
    EXPECT_GT(mx, 2.0) << m.Names()[k];
    EXPECT_LT(mx, 40.0) << m.Names()[k];
  }
}

TEST(GenericModel, UnknownNameIsAnError) {
  BlendshapeModel m;
  EXPECT_THROW(MakeGenericModel({"jawOpen", "tongueOut"}, GenericModelOptions(), &m), Error);
}

TEST(GenericModel, MouthClosedAtRestAndJawOpenOpensIt) {
  const BlendshapeModel &m = Generic();
  // Landmarks 60..62 are the upper inner lip, 63..65 the lower inner lip.
  const auto &lm = m.Landmarks();
  for (int k = 0; k < 3; ++k) {
    int32 up = lm[60 + k], lo = lm[63 + k];
    EXPECT_NE(up, lo);
    EXPECT_LT((m.Neutral().row(up) - m.Neutral().row(lo)).norm(), 1e-6);
  }
  VectorF x = VectorF::Zero(51);
  x(m.ShapeIndex("jawOpen")) = 1.0f;
  MatrixF v;
  m.Evaluate(x, &v);
  double gap = v(lm[61], 1) - v(lm[64], 1);
  EXPECT_GT(gap, 15.0);
  EXPECT_LT(gap, 40.0);
  // The chin swings down and back (a rotation about a hinge behind it).
  double chin_drop = m.Neutral()(lm[8], 1) - v(lm[8], 1);
  double chin_back = m.Neutral()(lm[8], 2) - v(lm[8], 2);
  EXPECT_GT(chin_drop, gap * 0.5);
  EXPECT_GT(chin_back, 5.0);
  // The forehead does not move.
  EXPECT_LT((v.row(lm[19]) - m.Neutral().row(lm[19])).norm(), 1e-3);
}

TEST(GenericModel, LeftAndRightShapesAreMirrorImages) {
  const BlendshapeModel &m = Generic();
  std::map<std::pair<long, long>, std::vector<int32>> at;
  const MatrixF &b0 = m.Neutral();
  for (int32 i = 0; i < m.NumVertices(); ++i)
    at[{std::lround(b0(i, 0) * 100), std::lround(b0(i, 1) * 100)}].push_back(i);
  for (const char *base : {"eyeBlink", "mouthSmile", "browOuterUp", "mouthLowerDown",
                           "cheekSquint", "noseSneer"}) {
    int32 kl = m.ShapeIndex(std::string(base) + "Left");
    int32 kr = m.ShapeIndex(std::string(base) + "Right");
    ASSERT_GE(kl, 0);
    int32 checked = 0;
    for (int32 i = 0; i < m.NumVertices(); ++i) {
      auto it = at.find({std::lround(-b0(i, 0) * 100), std::lround(b0(i, 1) * 100)});
      if (it == at.end() || it->second.size() != 1 || at[{std::lround(b0(i, 0) * 100), std::lround(b0(i, 1) * 100)}].size() != 1)
        continue;
      int32 j = it->second[0];
      const MatrixF &d = m.Deltas();
      EXPECT_NEAR(d(3 * i, kl), -d(3 * j, kr), 1e-4) << base;
      EXPECT_NEAR(d(3 * i + 1, kl), d(3 * j + 1, kr), 1e-4) << base;
      EXPECT_NEAR(d(3 * i + 2, kl), d(3 * j + 2, kr), 1e-4) << base;
      ++checked;
    }
    EXPECT_GT(checked, 1000);
  }
}

TEST(GenericModel, ShapesAreLocalToTheirRegion) {
  const BlendshapeModel &m = Generic();
  const MatrixF &b0 = m.Neutral();
  int32 blink = m.ShapeIndex("eyeBlinkLeft"), smile = m.ShapeIndex("mouthSmileLeft");
  for (int32 i = 0; i < m.NumVertices(); ++i) {
    if (b0(i, 1) < 0) {  // below the eyes
      EXPECT_LT(MaxDisplacement(m, blink, i), 1e-3);
    }
    if (b0(i, 1) > 20) {  // above the nose tip
      EXPECT_LT(MaxDisplacement(m, smile, i), 0.1);
    }
    if (b0(i, 0) < -30) {  // the other side
      EXPECT_LT(MaxDisplacement(m, smile, i), 0.1);
    }
  }
}

TEST(SyntheticSubject, DiffersSmoothlyAndReproducibly) {
  const BlendshapeModel &g = Generic();
  BlendshapeModel a, b, c;
  MakeSyntheticSubject(g, 7, SubjectOptions(), &a);
  MakeSyntheticSubject(g, 7, SubjectOptions(), &b);
  MakeSyntheticSubject(g, 8, SubjectOptions(), &c);
  EXPECT_EQ((a.Neutral() - b.Neutral()).norm(), 0.0f);
  double rms = std::sqrt((a.Neutral() - g.Neutral()).squaredNorm() / g.NumVertices());
  EXPECT_GT(rms, 2.0);
  EXPECT_LT(rms, 20.0);
  EXPECT_GT((a.Neutral() - c.Neutral()).norm(), 1.0f);
  // The lips still meet at rest.
  const auto &lm = a.Landmarks();
  EXPECT_LT((a.Neutral().row(lm[61]) - a.Neutral().row(lm[64])).norm(), 1e-4);
}

}  // namespace lipkit
