// face/geometry-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/geometry.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <random>

#include "base/log.h"

namespace lipkit {

TEST(Rotation, VectorRoundTripIncludingNearPi) {
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0, 1);
  for (int k = 0; k < 200; ++k) {
    Vec3 axis(g(rng), g(rng), g(rng));
    axis.normalize();
    double angle = (k < 20) ? M_PI - 1e-6 * k : std::fmod(std::fabs(g(rng)) * 2, M_PI);
    Vec3 r = angle * axis;
    Mat3 m = RotationFromVector(r);
    EXPECT_NEAR((m * m.transpose() - Mat3::Identity()).norm(), 0, 1e-12);
    EXPECT_NEAR(m.determinant(), 1.0, 1e-12);
    Mat3 back = RotationFromVector(VectorFromRotation(m));
    EXPECT_NEAR((back - m).norm(), 0, 1e-6) << "angle " << angle;
  }
}

TEST(Rotation, AngleBetween) {
  Mat3 a = RotationFromVector(Vec3(0.1, 0.2, -0.3));
  Mat3 b = RotationFromVector(Vec3(0, 0, 0.01)) * a;
  EXPECT_NEAR(RotationAngleBetween(a, b), 0.01, 1e-9);
}

TEST(RigidTransform, VectorRoundTrip) {
  double v[6] = {0.05, -0.1, 0.2, 10, -20, -600};
  RigidTransform t = RigidTransform::FromVector(v);
  auto w = t.ToVector();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(w[i], v[i], 1e-9);
}

TEST(Camera, ProjectUnprojectAndJacobianMatchFiniteDifferences) {
  Camera cam;
  Vec3 p(30, -20, -580);
  double u, v;
  cam.Project(p, &u, &v);
  Vec3 q = cam.Unproject(u, v, -p.z());
  EXPECT_NEAR((q - p).norm(), 0, 1e-9);
  double j[2][3];
  cam.ProjectJacobian(p, j);
  for (int c = 0; c < 3; ++c) {
    Vec3 dp = Vec3::Zero();
    dp(c) = 1e-4;
    double u1, v1, u2, v2;
    cam.Project(p + dp, &u1, &v1);
    cam.Project(p - dp, &u2, &v2);
    EXPECT_NEAR(j[0][c], (u1 - u2) / 2e-4, 1e-6);
    EXPECT_NEAR(j[1][c], (v1 - v2) / 2e-4, 1e-6);
  }
}

TEST(Camera, FileRoundTripAndErrors) {
  char tmpl[] = "/tmp/lk-cam-XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  std::string f = std::string(tmpl) + "/intrinsics.txt";
  Camera cam;
  cam.fx = 600.5;
  cam.depth_scale = 0.2;
  WriteCameraFile(f, cam);
  Camera back;
  ReadCameraFile(f, &back);
  EXPECT_TRUE(back == cam);
  {
    FILE *fp = fopen(f.c_str(), "w");
    fputs("width 640\nheight 480\nfx 500\n", fp);
    fclose(fp);
  }
  try {
    ReadCameraFile(f, &back);
    FAIL() << "expected an error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("missing field \"fy\""), std::string::npos);
  }
  unlink(f.c_str());
  rmdir(tmpl);
}

TEST(Normals, PlaneFacingViewer) {
  MatrixF v(3, 3);
  v << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  MatrixF n;
  ComputeVertexNormals(v, {{0, 1, 2}}, &n);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(n(i, 2), 1.0, 1e-6);
}

}  // namespace lipkit
