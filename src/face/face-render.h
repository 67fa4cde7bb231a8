// face/face-render.h -- z-buffered rasterisation of a blendshape mesh to a
// depth map and a shaded colour image, the depth-sensor noise model, and
// projected 2D landmarks with detector noise.  This is how lipkit makes RGB-D
// ground truth: no RGB-D face corpus is available to it.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FACE_FACE_RENDER_H_
#define LIPKIT_FACE_FACE_RENDER_H_

#include <random>
#include <string>
#include <vector>

#include "face/blendshape-model.h"
#include "face/geometry.h"
#include "face/png-io.h"
#include "util/options-itf.h"

namespace lipkit {

/// What a depth sensor and a landmark detector do to a perfect render.
struct SensorNoiseOptions {
  /// Std-dev of depth noise at depth-noise-ref, mm; it grows with the
  /// square of depth, as structured-light and time-of-flight sensors' does.
  float depth_noise = 1.0f;
  float depth_noise_ref = 600.0f;  ///< mm
  float hole_fraction = 0.05f;     ///< random dropout of measured pixels
  /// Pixels whose surface is seen at more than this angle from the viewing
  /// ray return nothing (degrees).
  float grazing_angle = 75.0f;
  /// Pixels next to a depth jump larger than this (mm) return nothing, as
  /// at the silhouette and where the nose occludes the cheek.
  float edge_jump = 20.0f;
  float landmark_noise = 1.0f;  ///< px, std-dev of each landmark coordinate
  /// A wall behind the head at this depth (mm); 0 for none.
  float background_depth = 0.0f;
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// Renders meshes already in camera space (V x 3, mm, z < 0).
class FaceRenderer {
 public:
  explicit FaceRenderer(const Camera &cam) : cam_(cam) {}

  /// Rasterises: fills the z-buffer (depth in mm, 0 where empty) and, if
  /// `color` is non-null, a shaded image (albedo from `colors`, V x 3, or a
  /// skin tone if it is empty; Lambertian light from above the camera).
  void Render(const MatrixF &verts, const std::vector<Triangle> &tris,
              const MatrixF &colors, RgbImage *color);

  /// Clean depth in mm from the last Render, width x height, 0 = none.
  const std::vector<float> &Depth() const { return depth_; }

  /// Applies the sensor model to the last render and encodes it with the
  /// camera's depth scale.
  void NoisyDepth(const SensorNoiseOptions &opts, std::mt19937 *rng,
                  DepthImage *out) const;

 private:
  Camera cam_;
  std::vector<float> depth_;    // mm
  std::vector<float> normal_;   // 3 per pixel, camera space, for noise
};

/// Projects the model's landmark vertices; noise_px = 0 for exact ones.
/// Output: 1 x 2L row (u0, v0, u1, v1, ...).
void ProjectLandmarks(const MatrixF &verts, const std::vector<int32> &landmarks,
                      const Camera &cam, float noise_px, std::mt19937 *rng,
                      VectorF *uv);

/// Renders model(x) as a portrait: the head `distance` mm in front of a
/// camera of the given size (focal length chosen so the face fills the
/// frame), turned by `yaw_deg` about the vertical axis (0 front, 35 a
/// three-quarter view) after `pose` (identity for a still head).
void RenderPortrait(const BlendshapeModel &model, const VectorF &x, const RigidTransform &pose,
                    int32 width, int32 height, double yaw_deg, RgbImage *img);

/// Places images side by side (equal heights), left to right.
void HConcat(const std::vector<RgbImage> &parts, RgbImage *out);

/// Camera-space vertices of model(x) under pose.
void PosedMesh(const BlendshapeModel &model, const VectorF &x,
               const RigidTransform &pose, MatrixF *verts);

}  // namespace lipkit

#endif  // LIPKIT_FACE_FACE_RENDER_H_
