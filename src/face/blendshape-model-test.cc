// face/blendshape-model-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/blendshape-model.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "base/log.h"

namespace lipkit {

namespace {
BlendshapeModel TinyModel() {
  BlendshapeModel m;
  MatrixF v(4, 3);
  v << 0, 0, 0, 10, 0, 0, 10, 10, 0, 0, 10, 1.5;
  m.SetMesh(v, {{0, 1, 2}, {0, 2, 3}});
  MatrixF d = MatrixF::Zero(12, 2);
  d(3 * 2 + 2, 0) = 2.5f;   // shape a lifts vertex 2
  d(3 * 3 + 0, 1) = -1.0f;  // shape b moves vertex 3 left
  m.SetShapes(d, {"shapeA", "shapeB"});
  m.SetLandmarks({1, 3});
  MatrixF c = MatrixF::Constant(4, 3, 0.5f);
  m.SetColors(c);
  return m;
}
std::string TempDir() {
  char tmpl[] = "/tmp/lk-bsm-XXXXXX";
  if (!mkdtemp(tmpl)) std::abort();
  return tmpl;
}
}  // namespace

TEST(BlendshapeModel, EvaluateIsNeutralPlusWeightedDeltas) {
  BlendshapeModel m = TinyModel();
  VectorF x(2);
  x << 0.5f, 1.0f;
  MatrixF v;
  m.Evaluate(x, &v);
  EXPECT_FLOAT_EQ(v(2, 2), 1.25f);
  EXPECT_FLOAT_EQ(v(3, 0), -1.0f);
  EXPECT_FLOAT_EQ(v(1, 0), 10.0f);
}

TEST(BlendshapeModel, BinaryAndTextRoundTrip) {
  BlendshapeModel m = TinyModel();
  for (bool binary : {true, false}) {
    std::stringstream ss;
    m.Write(ss, binary);
    BlendshapeModel back;
    back.Read(ss, binary);
    EXPECT_EQ(back.Names(), m.Names());
    EXPECT_EQ(back.Landmarks(), m.Landmarks());
    EXPECT_EQ(back.Triangles(), m.Triangles());
    EXPECT_LT((back.Neutral() - m.Neutral()).norm(), 1e-6);
    EXPECT_LT((back.Deltas() - m.Deltas()).norm(), 1e-6);
    EXPECT_LT((back.Colors() - m.Colors()).norm(), 1e-6);
  }
}

TEST(BlendshapeModel, FileAndObjRigRoundTrip) {
  std::string dir = TempDir();
  BlendshapeModel m = TinyModel();
  WriteBlendshapeModel(dir + "/m.mdl", true, m);
  BlendshapeModel a;
  ReadBlendshapeModel(dir + "/m.mdl", &a);
  EXPECT_LT((a.Deltas() - m.Deltas()).norm(), 1e-6);
  WriteObjRig(dir + "/rig", m);
  BlendshapeModel b;
  ReadBlendshapeModel(dir + "/rig", &b);
  EXPECT_EQ(b.Names(), m.Names());
  EXPECT_EQ(b.Landmarks(), m.Landmarks());
  EXPECT_EQ(b.Triangles(), m.Triangles());
  EXPECT_LT((b.Deltas() - m.Deltas()).norm(), 1e-5);
  EXPECT_LT((b.Colors() - m.Colors()).norm(), 1e-6);
  int rc = std::system(("rm -rf " + dir).c_str());
  EXPECT_EQ(rc, 0);
}

TEST(Obj, ReadsPolygonsSlashIndicesAndNegativeIndices) {
  std::string dir = TempDir();
  std::string f = dir + "/q.obj";
  FILE *fp = fopen(f.c_str(), "w");
  fputs("# quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
        "f 1/1/1 2/1/1 3/1/1 4/1/1\nf -4 -3 -2\n", fp);
  fclose(fp);
  MatrixF v, c;
  std::vector<Triangle> t;
  ReadObj(f, &v, &c, &t);
  EXPECT_EQ(v.rows(), 4);
  EXPECT_EQ(c.size(), 0);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(t[2], (Triangle{0, 1, 2}));
  fp = fopen(f.c_str(), "w");
  fputs("v 0 0 0\nv 1 0 0\nf 1 2 3\n", fp);
  fclose(fp);
  EXPECT_THROW(ReadObj(f, &v, &c, &t), Error);
  unlink(f.c_str());
  rmdir(dir.c_str());
}

TEST(BlendshapeModel, RigWithMismatchedShapeIsAnError) {
  std::string dir = TempDir();
  BlendshapeModel m = TinyModel();
  WriteObjRig(dir + "/rig", m);
  FILE *fp = fopen((dir + "/rig/shapes/shapeB.obj").c_str(), "w");
  fputs("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n", fp);
  fclose(fp);
  BlendshapeModel b;
  try {
    ReadBlendshapeModel(dir + "/rig", &b);
    FAIL();
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("shapeB.obj has 3 vertices"), std::string::npos)
        << e.what();
  }
  int rc = std::system(("rm -rf " + dir).c_str());
  EXPECT_EQ(rc, 0);
}

}  // namespace lipkit
