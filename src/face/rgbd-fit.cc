// face/rgbd-fit.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/rgbd-fit.h"

#include <cmath>

#include "base/log.h"
#include "face/png-io.h"

namespace lipkit {

void FitRgbdUtterance(const BlendshapeModel &model, const TrackerOptions &opts,
                      const std::string &dir, const std::string &key, MatrixF *bsc,
                      MatrixF *pose, MatrixF *residuals, UtteranceFitStats *stats) {
  RgbdUtterance utt;
  ReadRgbdUtterance(dir, key, &utt);
  if (utt.landmarks.cols() != 2 * model.NumLandmarks())
    LK_ERR << dir << "/landmarks.ark: " << utt.landmarks.cols() << " columns, the model has "
           << model.NumLandmarks() << " landmarks (expected " << 2 * model.NumLandmarks() << ")";
  *stats = UtteranceFitStats();
  stats->frames = utt.NumFrames();
  DepthLoader loader = [&](int32 t, DepthImage *depth) {
    if (!utt.has_depth[t]) return false;
    const std::string path = utt.DepthPath(t);
    try {
      ReadPng16(path, depth);
    } catch (const Error &e) {
      LK_WARN << "utterance " << key << " frame " << t << ": " << e.message()
              << "; fitting this frame from its landmarks";
      ++stats->bad_depth;
      return false;
    }
    if (depth->width != utt.cam.width || depth->height != utt.cam.height) {
      LK_WARN << "utterance " << key << " frame " << t << ": " << path << " is "
              << depth->width << " x " << depth->height << ", intrinsics.txt says "
              << utt.cam.width << " x " << utt.cam.height
              << "; fitting this frame from its landmarks";
      ++stats->bad_depth;
      return false;
    }
    ++stats->depth_frames;
    return true;
  };
  std::vector<FrameResult> res;
  TrackUtterance(model, utt.cam, opts, utt.landmarks, loader, &res);
  const int32 nf = utt.NumFrames();
  bsc->resize(nf, model.NumShapes());
  pose->resize(nf, 6);
  residuals->resize(nf, 4);
  int32 first_lost = -1;
  for (int32 t = 0; t < nf; ++t) {
    const FrameResult &r = res[t];
    bsc->row(t) = r.x.transpose();
    std::array<double, 6> p = r.pose.ToVector();
    for (int d = 0; d < 6; ++d) (*pose)(t, d) = static_cast<float>(p[d]);
    (*residuals)(t, 0) = r.depth_rms;
    (*residuals)(t, 1) = r.landmark_rms;
    (*residuals)(t, 2) = static_cast<float>(r.num_pairs);
    (*residuals)(t, 3) = static_cast<float>(static_cast<int>(r.status));
    if (r.status == FrameStatus::kLost) {
      ++stats->lost;
      if (first_lost < 0) first_lost = t;
    }
    // One warning per run of lost frames, when it ends, so that a long
    // occlusion does not flood the log.
    bool run_ends = first_lost >= 0 && (t + 1 == nf || res[t + 1].status != FrameStatus::kLost);
    if (run_ends) {
      LK_WARN << "utterance " << key << " frames " << first_lost << "-" << t
              << ": face lost (no depth match and no landmarks); "
              << (t + 1 < nf ? "tracking recovers at frame " + std::to_string(t + 1)
                             : std::string("until the end"))
              << ", the lost frames hold the nearest estimate";
      first_lost = -1;
    }
  }
}

void AccumulateFitErrors(const MatrixF &bsc_true, const MatrixF &bsc_est,
                         const MatrixF &pose_true, const MatrixF &pose_est,
                         FitErrors *errors) {
  if (bsc_true.rows() != bsc_est.rows() || bsc_true.cols() != bsc_est.cols())
    LK_ERR << "BSC matrices differ in shape: " << bsc_true.rows() << " x " << bsc_true.cols()
           << " vs " << bsc_est.rows() << " x " << bsc_est.cols();
  errors->abs_err += (bsc_true - bsc_est).cwiseAbs().cast<double>().sum();
  errors->coefs += bsc_true.size();
  errors->frames += bsc_true.rows();
  if (pose_true.size() == 0 && pose_est.size() == 0) return;
  if (pose_true.rows() != bsc_true.rows() || pose_est.rows() != bsc_true.rows() ||
      pose_true.cols() != 6 || pose_est.cols() != 6)
    LK_ERR << "pose matrices must be T x 6 with the BSCs' T = " << bsc_true.rows();
  for (int32 t = 0; t < pose_true.rows(); ++t) {
    double a[6], b[6];
    for (int d = 0; d < 6; ++d) a[d] = pose_true(t, d), b[d] = pose_est(t, d);
    RigidTransform ta = RigidTransform::FromVector(a), tb = RigidTransform::FromVector(b);
    errors->rot_deg += RotationAngleBetween(ta.rotation, tb.rotation) * 180.0 / M_PI;
    errors->trans_mm += (ta.translation - tb.translation).norm();
    ++errors->pose_frames;
  }
}

void OffsetFreePoseErrors(const std::vector<MatrixF> &pose_true,
                          const std::vector<MatrixF> &pose_est, double *rot_deg,
                          double *trans_mm) {
  if (pose_true.size() != pose_est.size())
    LK_ERR << pose_true.size() << " true pose matrices but " << pose_est.size() << " estimates";
  auto pose_at = [](const MatrixF &m, int32 t) {
    double v[6];
    for (int d = 0; d < 6; ++d) v[d] = m(t, d);
    return RigidTransform::FromVector(v);
  };
  // D_t = true_t^-1 est_t: R_t^T R_e and R_t^T (t_e - t_t); averaged.
  Vec3 w = Vec3::Zero(), tr = Vec3::Zero();
  int64 n = 0;
  for (std::size_t u = 0; u < pose_true.size(); ++u) {
    const MatrixF &a = pose_true[u], &b = pose_est[u];
    if (a.rows() != b.rows() || a.cols() != 6 || b.cols() != 6)
      LK_ERR << "pose matrices must both be T x 6, got " << a.rows() << " x " << a.cols()
             << " and " << b.rows() << " x " << b.cols();
    for (int32 t = 0; t < a.rows(); ++t) {
      RigidTransform ta = pose_at(a, t), tb = pose_at(b, t);
      w += VectorFromRotation(ta.rotation.transpose() * tb.rotation);
      tr += ta.rotation.transpose() * (tb.translation - ta.translation);
      ++n;
    }
  }
  *rot_deg = *trans_mm = 0;
  if (n == 0) return;
  const Mat3 rd = RotationFromVector(w / n);
  const Vec3 td = tr / n;
  double sr = 0, st = 0;
  for (std::size_t u = 0; u < pose_true.size(); ++u)
    for (int32 t = 0; t < pose_true[u].rows(); ++t) {
      RigidTransform ta = pose_at(pose_true[u], t), tb = pose_at(pose_est[u], t);
      sr += RotationAngleBetween(ta.rotation * rd, tb.rotation) * 180.0 / M_PI;
      st += (ta.rotation * td + ta.translation - tb.translation).norm();
    }
  *rot_deg = sr / n;
  *trans_mm = st / n;
}

}  // namespace lipkit
