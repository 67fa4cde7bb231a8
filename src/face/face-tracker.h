// face/face-tracker.h -- per-frame RGB-D face tracking: rigid ICP with
// point-to-plane constraints, then the blendshape coefficients (BSCs) that
// minimise
//     w_d sum_i (n_i . (v_i(x) - vbar_i))^2 + w_l sum_j ||pi(v_j(x)) - u_j||^2
//     + w_r sum_k s_k x_k,   0 <= x <= 1,
// where vbar_i is the depth-map point that vertex i projects to, n_i the
// depth map's normal there, u_j the detected 2D landmarks, and s_k = 1, or
// l1_pair_scale for each half of a Left/Right pair of shapes.  The problem is
// linearised about the current x (Gauss-Newton) and each linear problem is
// solved by Gauss-Seidel sweeps on its normal equations; with x >= 0 the L1
// term is linear, so each coordinate step is a clamped 1-D solve.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FACE_FACE_TRACKER_H_
#define LIPKIT_FACE_FACE_TRACKER_H_

#include <functional>
#include <string>
#include <vector>

#include "face/blendshape-model.h"
#include "face/geometry.h"
#include "face/png-io.h"
#include "util/options-itf.h"

namespace lipkit {

struct TrackerOptions {
  int32 icp_iters = 6;           ///< rigid Gauss-Newton steps per pass
  int32 passes = 3;              ///< alternations of rigid and BSC solves
  int32 bsc_iters = 4;           ///< Gauss-Newton steps of the BSC solve
  int32 gs_sweeps = 30;          ///< Gauss-Seidel sweeps per BSC step
  float max_pair_dist = 12.0f;   ///< mm: farther ICP pairs are rejected
  float max_normal_angle = 60.0f;  ///< degrees between model and data normals
  int32 max_points = 4000;       ///< model vertices used for the depth term
  int32 normal_radius = 4;       ///< px: plane-fit window for data normals
  /// Self-occlusion test: a vertex is used only if no model vertex within
  /// its cell of this size (px) is more than 4 mm nearer the camera.
  int32 visibility_cell = 6;
  float depth_weight = 1.0f;     ///< w_d, per mm^2
  float landmark_weight = 1.0f;  ///< w_l, per px^2
  float l1_weight = 20.0f;       ///< w_r
  /// Factor on w_r for each half of a Left/Right pair (mouthPressLeft and
  /// mouthPressRight): a symmetric motion split into two shapes should cost
  /// what one shape of the same size costs, not twice as much.
  float l1_pair_scale = 0.5f;
  /// Weight of ||x - x_prev||^2 on frames with depth, and on frames with
  /// landmarks only, where it keeps the shapes that landmarks cannot see
  /// at their last depth-based values instead of letting L1 zero them.
  float temporal_weight = 30.0f;
  float temporal_weight_no_depth = 100.0f;
  /// A frame with fewer depth pairs than this and no landmarks is lost.
  int32 min_pairs = 150;
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

enum class FrameStatus { kDepthAndLandmarks = 0, kLandmarksOnly = 1, kDepthOnly = 2, kLost = 3 };

struct FrameResult {
  VectorF x;                 ///< NumShapes() BSCs
  RigidTransform pose;       ///< model -> camera
  float depth_rms = 0;       ///< mm, over accepted pairs
  float landmark_rms = 0;    ///< px
  int32 num_pairs = 0;
  FrameStatus status = FrameStatus::kLost;
};

class FaceTracker {
 public:
  FaceTracker(const BlendshapeModel &model, const Camera &cam,
              const TrackerOptions &opts);

  /// Forgets the previous frame (the next frame initialises from its
  /// landmarks).
  void Reset();

  /// Tracks one frame.  `depth` (camera-sized, depth-PNG units) and
  /// `landmarks` (2 L values u0 v0 u1 v1 ..., NaN where undetected) may
  /// each be null; with neither, or when the face is not found, the frame
  /// is lost: the previous estimate is returned with status kLost and the
  /// next frame re-initialises.
  FrameResult Track(const DepthImage *depth, const VectorF *landmarks);

  /// Tracks one frame starting from a given estimate (e.g. interpolated
  /// between neighbouring depth frames): x_prior is both the warm start and
  /// the target of the temporal term; with fix_pose the pose is kept.
  FrameResult TrackFrom(const DepthImage *depth, const VectorF *landmarks,
                        const VectorF &x_prior, const RigidTransform &pose_init,
                        bool fix_pose = false);

 private:
  void CheckInputs(const DepthImage *depth, const VectorF *landmarks) const;
  FrameResult Solve(const DepthImage *depth, const VectorF *uv, const VectorF &x_prev,
                    const RigidTransform &pose_prev);
  struct Pair {
    int32 vertex;
    Vec3 target, normal;  // camera space
  };
  void PosedVertices(const VectorF &x, const RigidTransform &pose);
  void FindPairs(const DepthImage &depth, std::vector<Pair> *pairs);
  /// Pose of the current x_ from the landmarks; with depth, the distance
  /// from the depth under them (landmarks alone confuse size and distance).
  bool InitFromLandmarks(const VectorF &uv, const DepthImage *depth);
  void SolveRigid(const DepthImage *depth, const VectorF *uv, int32 iters);
  void SolveBsc(const DepthImage *depth, const VectorF *uv, const VectorF &x_prev);
  void Residuals(const DepthImage *depth, const VectorF *uv, FrameResult *r);
  int32 ValidLandmarks(const VectorF *uv) const;

  const BlendshapeModel &model_;
  Camera cam_;
  TrackerOptions opts_;
  std::vector<int32> sample_;   // vertices used for the depth term
  void UpdateVisibility();
  MatrixF posed_, normals_;     // all vertices, camera space
  std::vector<char> visible_;   // per vertex, from UpdateVisibility()
  // Depth normals are fitted once per pixel and frame: the ICP and BSC
  // steps of one frame revisit mostly the same pixels.
  bool CachedNormal(const DepthImage &depth, int32 u, int32 v, Vec3 *q, Vec3 *n);
  std::vector<uint32> normal_stamp_;
  std::vector<float> normal_cache_;  // 6 per pixel: point, normal (or NaN)
  uint32 frame_id_ = 0;
  std::vector<float> cell_depth_;
  VectorF x_;
  RigidTransform pose_;
  bool initialised_ = false;
  bool fix_pose_ = false;
  std::vector<Pair> pairs_;
  std::vector<double> half_l1_;  // per shape
};

/// Loads the depth frame of frame t; returns false when the frame has none
/// (or it could not be read: the loader warns, naming the file).
typedef std::function<bool(int32 t, DepthImage *depth)> DepthLoader;

/// Tracks a whole utterance of landmarks.rows() frames.  First the frames
/// with depth, in order, each warm-started from the previous one; then
/// every other frame from its landmarks, starting from (and regularised
/// towards) the BSCs and pose interpolated between the nearest depth frames
/// on either side.  Depth runs at half the colour rate in the capture this
/// follows, and landmarks alone cannot see shapes such as cheekPuff.
void TrackUtterance(const BlendshapeModel &model, const Camera &cam,
                    const TrackerOptions &opts, const MatrixF &landmarks,
                    const DepthLoader &load_depth, std::vector<FrameResult> *results);

/// Interpolates rigid transforms: a at s = 0, b at s = 1 (rotation along
/// the geodesic).
RigidTransform InterpolatePose(const RigidTransform &a, const RigidTransform &b, double s);

/// Estimates the depth map's unit normal at pixel (u, v) by a plane fit over
/// a (2 radius + 1)^2 window (every other pixel), ignoring pixels more than
/// 10 mm from the centre's depth.  Returns false where there is too little
/// support.  `point` receives the back-projected centre.
bool DepthNormalAt(const DepthImage &depth, const Camera &cam, int32 u, int32 v,
                   int32 radius, Vec3 *point, Vec3 *normal);

}  // namespace lipkit

#endif  // LIPKIT_FACE_FACE_TRACKER_H_
