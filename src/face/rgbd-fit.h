// face/rgbd-fit.h -- fitting one RGB-D utterance directory (the work of
// bsc-fit-rgbd) and the error measures against ground truth.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FACE_RGBD_FIT_H_
#define LIPKIT_FACE_RGBD_FIT_H_

#include <string>
#include <vector>

#include "face/face-tracker.h"
#include "face/synth-data.h"

namespace lipkit {

struct UtteranceFitStats {
  int32 frames = 0;
  int32 depth_frames = 0;   ///< frames whose depth was read and used
  int32 bad_depth = 0;      ///< depth frames missing or unreadable (warned)
  int32 lost = 0;           ///< frames where the face was lost (warned)
};

/// Fits an utterance directory (see face/synth-data.h for the layout).
/// Per-frame problems (a missing or unreadable depth PNG, a depth image of
/// the wrong size, a frame with no face) are warnings naming the utterance,
/// frame and file; those frames use what remains (landmarks, interpolation).
/// Outputs: bsc T x n, pose T x 6 (rotation vector rad, translation mm),
/// residuals T x 4 (depth RMS mm, landmark RMS px, depth pairs, status).
void FitRgbdUtterance(const BlendshapeModel &model, const TrackerOptions &opts,
                      const std::string &dir, const std::string &key, MatrixF *bsc,
                      MatrixF *pose, MatrixF *residuals, UtteranceFitStats *stats);

/// Accumulated errors of estimates against ground truth.
struct FitErrors {
  double abs_err = 0;     // sum over frames and coefficients
  double rot_deg = 0;     // sum over frames
  double trans_mm = 0;    // sum over frames
  int64 frames = 0, coefs = 0, pose_frames = 0;
  double Mae() const { return coefs ? abs_err / coefs : 0; }
  double RotationDeg() const { return pose_frames ? rot_deg / pose_frames : 0; }
  double TranslationMm() const { return pose_frames ? trans_mm / pose_frames : 0; }
};

/// Adds one utterance (matrices must have equal shapes; pose may be empty).
void AccumulateFitErrors(const MatrixF &bsc_true, const MatrixF &bsc_est,
                         const MatrixF &pose_true, const MatrixF &pose_est,
                         FitErrors *errors);

/// Mean pose errors (degrees, mm) once one constant rigid offset D in the
/// model's frame is taken out (est ~ true * D, D the mean of true^-1 * est):
/// a personalised model is fixed by the data only up to such an offset of
/// its frame, which every fitted pose then carries.  Poses are T x 6.
void OffsetFreePoseErrors(const std::vector<MatrixF> &pose_true,
                          const std::vector<MatrixF> &pose_est, double *rot_deg,
                          double *trans_mm);

}  // namespace lipkit

#endif  // LIPKIT_FACE_RGBD_FIT_H_
