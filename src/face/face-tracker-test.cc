// face/face-tracker-test.cc -- the tracker on rendered ground truth.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/face-tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "base/log.h"
#include "face/face-render.h"
#include "face/generic-model.h"
#include "face/synth-data.h"

namespace lipkit {

namespace {

const BlendshapeModel &Subject() {
  static BlendshapeModel *m = [] {
    std::vector<std::string> names;
    ReadNamesFile("conf/bsc_names_51.txt", &names);
    BlendshapeModel g;
    MakeGenericModel(names, GenericModelOptions(), &g);
    auto *s = new BlendshapeModel;
    MakeSyntheticSubject(g, 11, SubjectOptions(), s);
    return s;
  }();
  return *m;
}

struct Errors {
  double mae = 0, rot_deg = 0, trans_mm = 0;
  int32 lost = 0;
};

// Renders `frames` frames (depth every `depth_every` frames, landmarks on
// all) and tracks them as one utterance; frames listed in `blank` have
// neither depth nor landmarks.
Errors RunScenario(const SensorNoiseOptions &noise, int32 frames, uint32 seed,
                   const std::vector<int32> &blank = {},
                   const TrackerOptions &topts = TrackerOptions(), int32 depth_every = 2) {
  const BlendshapeModel &m = Subject();
  MatrixF bsc, pose;
  SynthesizeTrajectory(m.Names(), frames, TrajectoryOptions(), seed, &bsc, &pose);
  Camera cam;
  FaceRenderer renderer(cam);
  std::mt19937 rng(seed + 1);
  MatrixF lms(frames, 2 * m.NumLandmarks());
  std::vector<RigidTransform> truth(frames);
  auto is_blank = [&](int32 t) { return std::find(blank.begin(), blank.end(), t) != blank.end(); };
  auto posed = [&](int32 t, MatrixF *verts) {
    double p6[6];
    for (int d = 0; d < 6; ++d) p6[d] = pose(t, d);
    truth[t] = RigidTransform::FromVector(p6);
    PosedMesh(m, bsc.row(t).transpose(), truth[t], verts);
  };
  for (int32 t = 0; t < frames; ++t) {
    MatrixF verts;
    posed(t, &verts);
    VectorF uv;
    ProjectLandmarks(verts, m.Landmarks(), cam, noise.landmark_noise, &rng, &uv);
    if (is_blank(t)) uv.setConstant(std::numeric_limits<float>::quiet_NaN());
    lms.row(t) = uv.transpose();
  }
  DepthLoader loader = [&](int32 t, DepthImage *depth) {
    if (t % depth_every != 0 || is_blank(t)) return false;
    MatrixF verts;
    posed(t, &verts);
    renderer.Render(verts, m.Triangles(), MatrixF(), nullptr);
    std::mt19937 frame_rng(seed * 1000 + t);
    renderer.NoisyDepth(noise, &frame_rng, depth);
    return true;
  };
  std::vector<FrameResult> res;
  TrackUtterance(m, cam, topts, lms, loader, &res);
  Errors e;
  int32 counted = 0;
  VectorF per_shape = VectorF::Zero(m.NumShapes());
  for (int32 t = 0; t < frames; ++t) {
    const FrameResult &r = res[t];
    VectorF x = bsc.row(t).transpose();
    per_shape += (r.x - x).cwiseAbs() / frames;
    if (is_blank(t)) {
      EXPECT_EQ(r.status, FrameStatus::kLost) << "frame " << t;
      ++e.lost;
    } else {
      EXPECT_NE(r.status, FrameStatus::kLost) << "frame " << t;
    }
    if (std::getenv("LIPKIT_TRACE")) {
      int32 worst;
      (r.x - x).cwiseAbs().maxCoeff(&worst);
      std::printf("t %d st %d mae %.4f worst %s est %.3f true %.3f rot %.3f pairs %d drms %.2f lrms %.2f\n",
                  t, static_cast<int>(r.status), (r.x - x).cwiseAbs().sum() / x.size(),
                  m.Names()[worst].c_str(), r.x(worst), x(worst),
                  RotationAngleBetween(r.pose.rotation, truth[t].rotation) * 180 / M_PI,
                  r.num_pairs, r.depth_rms, r.landmark_rms);
    }
    e.mae += (r.x - x).cwiseAbs().sum() / x.size();
    e.rot_deg += RotationAngleBetween(r.pose.rotation, truth[t].rotation) * 180 / M_PI;
    e.trans_mm += (r.pose.translation - truth[t].translation).norm();
    ++counted;
  }
  if (std::getenv("LIPKIT_TRACE_SHAPES"))
    for (int32 k = 0; k < m.NumShapes(); ++k)
      if (per_shape(k) > 0.02)
        std::printf("  %s %.4f (truth mean %.4f)\n", m.Names()[k].c_str(), per_shape(k),
                    bsc.col(k).mean());
  e.mae /= counted;
  e.rot_deg /= counted;
  e.trans_mm /= counted;
  return e;
}

}  // namespace

TEST(DepthNormalAt, RecoversTheNormalOfATiltedPlane) {
  Camera cam;
  FaceRenderer r(cam);
  MatrixF v(4, 3);
  v << -300, -300, -500, 300, -300, -700, 300, 300, -700, -300, 300, -500;
  r.Render(v, {{0, 1, 2}, {0, 2, 3}}, MatrixF(), nullptr);
  DepthImage d;
  d.Resize(cam.width, cam.height, 1);
  for (std::size_t p = 0; p < d.data.size(); ++p)
    d.data[p] = static_cast<uint16>(std::lround(r.Depth()[p] * 10));  // 0.1 mm units
  cam.depth_scale = 0.1;
  Vec3 q, n, expect = Vec3(200, 0, 600).normalized();
  ASSERT_TRUE(DepthNormalAt(d, cam, 320, 240, 4, &q, &n));
  EXPECT_GT(n.dot(expect), std::cos(0.5 * M_PI / 180)) << n.transpose() << " / " << expect.transpose();
  EXPECT_NEAR(q.z(), -600, 0.5);
}

TEST(FaceTracker, ExactOnNoiseFreeRenders) {
  SensorNoiseOptions clean;
  clean.depth_noise = 0;
  clean.hole_fraction = 0;
  clean.landmark_noise = 0;
  Errors e = RunScenario(clean, 40, 5);
  std::printf("noise-free: BSC MAE %.4f, rotation %.3f deg, translation %.3f mm\n", e.mae,
              e.rot_deg, e.trans_mm);
  EXPECT_LT(e.mae, 0.01);
  EXPECT_LT(e.rot_deg, 0.2);
  EXPECT_LT(e.trans_mm, 0.5);
}

TEST(FaceTracker, MeetsTheAccuracyTargetsWithSensorNoise) {
  // Depth 1 mm at 0.6 m, landmarks 1 px, 5% holes: the defaults.
  Errors e = RunScenario(SensorNoiseOptions(), 120, 7);
  std::printf("default noise: BSC MAE %.4f, rotation %.3f deg, translation %.3f mm\n",
              e.mae, e.rot_deg, e.trans_mm);
  EXPECT_LE(e.mae, 0.02);
  EXPECT_LE(e.rot_deg, 0.5);
  EXPECT_LE(e.trans_mm, 1.0);
}

TEST(FaceTracker, RecoversAfterTheFaceIsLost) {
  Errors e = RunScenario(SensorNoiseOptions(), 60, 9, {20, 21, 22});
  EXPECT_EQ(e.lost, 3);
  EXPECT_LE(e.mae, 0.03);
  EXPECT_LE(e.rot_deg, 1.0);
}

TEST(FaceTracker, FindsAHeadLargerThanTheModelAtItsDistance) {
  // Landmarks alone place a head 8% larger than the model about 8% (some
  // 50 mm at 0.6 m) too far away: every ICP pair is then beyond
  // max_pair_dist and the frame was tracked from the landmarks alone, at
  // the wrong distance (a subject of the quick recipe was 19 mm off after
  // personalisation this way).  The depth under the landmarks must fix it.
  const BlendshapeModel &m = Subject();
  BlendshapeModel big = m;
  big.Neutral() *= 1.08f;
  big.Deltas() *= 1.08f;
  Camera cam;
  FaceRenderer renderer(cam);
  RigidTransform truth;
  truth.translation = Vec3(10, -5, -600);
  MatrixF verts;
  VectorF x = VectorF::Zero(m.NumShapes());
  PosedMesh(big, x, truth, &verts);
  renderer.Render(verts, big.Triangles(), MatrixF(), nullptr);
  SensorNoiseOptions noise;
  std::mt19937 rng(3);
  DepthImage depth;
  renderer.NoisyDepth(noise, &rng, &depth);
  VectorF uv;
  ProjectLandmarks(verts, big.Landmarks(), cam, noise.landmark_noise, &rng, &uv);
  FaceTracker tracker(m, cam, TrackerOptions());
  FrameResult r = tracker.Track(&depth, &uv);
  EXPECT_EQ(r.status, FrameStatus::kDepthAndLandmarks);
  EXPECT_GT(r.num_pairs, 1000);
  EXPECT_LT(r.depth_rms, 4.0);
  // The model's tip of the nose lands on the subject's (within the 8% of
  // the nose's own height that a smaller model cannot match).
  int32 tip = 0;
  for (int32 i = 0; i < m.NumVertices(); ++i)
    if (m.Neutral()(i, 2) > m.Neutral()(tip, 2)) tip = i;
  Vec3 tip_true(verts(tip, 0), verts(tip, 1), verts(tip, 2));
  Vec3 tip_fit = r.pose.Apply(Vec3(m.Neutral()(tip, 0), m.Neutral()(tip, 1), m.Neutral()(tip, 2)));
  EXPECT_LT((tip_fit - tip_true).norm(), 10.0) << tip_fit.transpose() << " / " << tip_true.transpose();
}

TEST(FaceTracker, RejectsDepthOfTheWrongSize) {
  Camera cam;
  FaceTracker tracker(Subject(), cam, TrackerOptions());
  DepthImage d;
  d.Resize(320, 240, 1);
  try {
    tracker.Track(&d, nullptr);
    FAIL();
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("320 x 240"), std::string::npos);
  }
}

}  // namespace lipkit
