// face/face-render-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/face-render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "base/log.h"
#include "face/generic-model.h"

namespace lipkit {

namespace {
// A square of side 2 s at depth d, tilted by `tilt` radians about the y axis.
void Quad(double s, double d, double tilt, MatrixF *v, std::vector<Triangle> *t) {
  v->resize(4, 3);
  double c = std::cos(tilt), sn = std::sin(tilt);
  double xy[4][2] = {{-s, -s}, {s, -s}, {s, s}, {-s, s}};
  for (int i = 0; i < 4; ++i)
    v->row(i) << xy[i][0] * c, xy[i][1], -d - xy[i][0] * sn;
  *t = {{0, 1, 2}, {0, 2, 3}};
}
}  // namespace

TEST(FaceRenderer, TiltedPlaneDepthIsPerspectiveCorrect) {
  Camera cam;
  FaceRenderer r(cam);
  MatrixF v;
  std::vector<Triangle> t;
  double tilt = 0.6;
  Quad(300, 600, tilt, &v, &t);
  r.Render(v, t, MatrixF(), nullptr);
  // Plane through (0, 0, -600) with normal (sin, 0, cos): ray depth d
  // satisfies n . (d * ray) = n . p0.
  Vec3 n(std::sin(tilt), 0, std::cos(tilt));
  int32 covered = 0;
  for (int32 y = 0; y < cam.height; y += 7)
    for (int32 x = 0; x < cam.width; x += 7) {
      float d = r.Depth()[y * cam.width + x];
      if (d <= 0) continue;
      ++covered;
      Vec3 ray = cam.Unproject(x, y, 1.0);
      double expect = n.dot(Vec3(0, 0, -600)) / n.dot(ray);
      EXPECT_NEAR(d, expect, 1e-3 * expect);
    }
  EXPECT_GT(covered, 3000);
}

TEST(FaceRenderer, BackFacesAreCulled) {
  Camera cam;
  FaceRenderer r(cam);
  MatrixF v;
  std::vector<Triangle> t;
  Quad(100, 600, 0, &v, &t);
  for (auto &tri : t) std::swap(tri[1], tri[2]);
  r.Render(v, t, MatrixF(), nullptr);
  for (float d : r.Depth()) ASSERT_EQ(d, 0.0f);
}

TEST(SensorNoise, StatisticsFollowTheModel) {
  Camera cam;
  FaceRenderer r(cam);
  MatrixF v;
  std::vector<Triangle> t;
  Quad(400, 600, 0, &v, &t);
  r.Render(v, t, MatrixF(), nullptr);
  SensorNoiseOptions opts;
  std::mt19937 rng(3);
  DepthImage img;
  r.NoisyDepth(opts, &rng, &img);
  double sum = 0, sum2 = 0;
  int64 n = 0, holes = 0;
  for (std::size_t p = 0; p < img.data.size(); ++p) {
    if (r.Depth()[p] <= 0) continue;
    if (img.data[p] == 0) {
      ++holes;
      continue;
    }
    double e = img.data[p] - r.Depth()[p];
    sum += e;
    sum2 += e * e;
    ++n;
  }
  // 1 mm Gaussian noise plus rounding to whole mm (variance 1/12).
  double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sd, std::sqrt(1.0 + 1.0 / 12), 0.03);
  EXPECT_NEAR(static_cast<double>(holes) / (n + holes), 0.05, 0.005);
  // Seen at 80 degrees, a surface returns nothing: near the image centre
  // column the viewing ray is within 2.2 degrees of the optical axis.
  Quad(400, 600, 80 * M_PI / 180, &v, &t);
  r.Render(v, t, MatrixF(), nullptr);
  r.NoisyDepth(opts, &rng, &img);
  int32 seen = 0;
  for (int32 y = 0; y < cam.height; ++y)
    for (int32 x = 300; x < 340; ++x) {
      seen += r.Depth()[y * cam.width + x] > 0;
      ASSERT_EQ(img.At(x, y), 0);
    }
  EXPECT_GT(seen, 1000);
}

TEST(FaceRenderer, RendersTheGenericFace) {
  std::vector<std::string> names;
  ReadNamesFile("conf/bsc_names_51.txt", &names);
  BlendshapeModel m;
  MakeGenericModel(names, GenericModelOptions(), &m);
  Camera cam;
  FaceRenderer r(cam);
  double pose[6] = {0, 0, 0, 0, 0, -600};
  VectorF x = VectorF::Zero(51);
  MatrixF v;
  PosedMesh(m, x, RigidTransform::FromVector(pose), &v);
  RgbImage rgb;
  r.Render(v, m.Triangles(), m.Colors(), &rgb);
  // The nose tip is the nearest point; the face covers a plausible area.
  VectorF uv;
  ProjectLandmarks(v, m.Landmarks(), cam, 0, nullptr, &uv);
  int32 covered = 0;
  float nearest = 1e9;
  for (float d : r.Depth())
    if (d > 0) ++covered, nearest = std::min(nearest, d);
  EXPECT_GT(covered, 20000);
  EXPECT_LT(covered, 80000);
  EXPECT_NEAR(nearest, 600 - 118, 6);
  for (int j = 0; j < uv.size(); j += 2) {
    EXPECT_GT(uv(j), 0);
    EXPECT_LT(uv(j), cam.width);
  }
  // With the jaw open, the lips part and the dark cavity shows between.
  x(m.ShapeIndex("jawOpen")) = 1;
  PosedMesh(m, x, RigidTransform::FromVector(pose), &v);
  RgbImage open;
  r.Render(v, m.Triangles(), m.Colors(), &open);
  ProjectLandmarks(v, m.Landmarks(), cam, 0, nullptr, &uv);
  int32 cu = static_cast<int32>(std::lround(0.5 * (uv(2 * 61) + uv(2 * 64))));
  int32 cv = static_cast<int32>(std::lround(0.4 * uv(2 * 61 + 1) + 0.6 * uv(2 * 64 + 1)));
  EXPECT_LT(open.At(cu, cv, 1), 60) << "the mouth interior should be dark";
  EXPECT_GT(rgb.At(cu, cv, 0), 90) << "closed lips are lit";
  if (const char *dir = std::getenv("LIPKIT_TEST_IMAGES")) {
    WritePngRgb(std::string(dir) + "/face-neutral.png", rgb);
    WritePngRgb(std::string(dir) + "/face-jaw-open.png", open);
    const char *looks[] = {"mouthSmileLeft", "mouthPucker", "eyeBlinkLeft", "browInnerUp",
                           "cheekPuff", "mouthFunnel", "jawLeft", "mouthFrownRight"};
    for (const char *s : looks) {
      VectorF y = VectorF::Zero(51);
      y(m.ShapeIndex(s)) = 1;
      double p3[6] = {0, 0.5, 0, 0, 0, -600};
      PosedMesh(m, y, RigidTransform::FromVector(s[0] == 'c' ? p3 : pose), &v);
      RgbImage img;
      r.Render(v, m.Triangles(), m.Colors(), &img);
      WritePngRgb(std::string(dir) + "/face-" + s + ".png", img);
    }
    SensorNoiseOptions so;
    so.background_depth = 1000;
    std::mt19937 rng(1);
    DepthImage d;
    r.NoisyDepth(so, &rng, &d);
    RgbImage vis;
    vis.Resize(d.width, d.height, 3);
    for (std::size_t p = 0; p < d.data.size(); ++p) {
      int g = d.data[p] == 0 ? 0 : std::max(0, std::min(255, (640 - d.data[p]) * 2));
      for (int c = 0; c < 3; ++c) vis.data[3 * p + c] = static_cast<uint8>(g);
    }
    WritePngRgb(std::string(dir) + "/depth-vis.png", vis);
  }
}

}  // namespace lipkit

namespace lipkit {

TEST(RenderPortrait, ViewsDifferAndPanelsConcatenate) {
  std::vector<std::string> names;
  ReadNamesFile("conf/bsc_names_51.txt", &names);
  BlendshapeModel m;
  GenericModelOptions go;
  go.grid_spacing = 6;
  MakeGenericModel(names, go, &m);
  VectorF x = VectorF::Zero(m.NumShapes());
  RgbImage front, side, both;
  RenderPortrait(m, x, RigidTransform(), 120, 100, 0, &front);
  RenderPortrait(m, x, RigidTransform(), 120, 100, 35, &side);
  ASSERT_EQ(front.width, 120);
  ASSERT_EQ(front.height, 100);
  // The face is centred and fills a good part of the frame.
  int32 lit = 0;
  for (int32 y = 0; y < 100; ++y)
    for (int32 xx = 0; xx < 120; ++xx) lit += front.At(xx, y, 0) > 120;
  EXPECT_GT(lit, 2000);
  EXPECT_GT(front.At(60, 50, 0), 120);
  int32 differ = 0;
  for (std::size_t i = 0; i < front.data.size(); ++i) differ += front.data[i] != side.data[i];
  EXPECT_GT(differ, 1000);
  HConcat({front, side}, &both);
  ASSERT_EQ(both.width, 240);
  EXPECT_EQ(both.At(130, 40, 1), side.At(10, 40, 1));
  EXPECT_EQ(both.At(10, 40, 2), front.At(10, 40, 2));
}

}  // namespace lipkit
