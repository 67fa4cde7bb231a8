// face/personalize.h -- example-based personalisation of the generic model
// to one subject from RGB-D sequences of known expressions.
//
// The subject's neutral is the generic neutral plus a smooth displacement
// field, and each blendshape the generic delta plus a smooth correction
// confined to where that shape moves; both fields are sums of Gaussian
// radial basis functions on a grid over the face.  With the head pose of
// every frame tracked (rigid ICP and landmarks, expression weights known),
// the fields are fitted by regularised least squares to the depth maps
// (point-to-plane) and the 2D landmarks: first the neutral from the
// frames whose weights are all zero, together with the head's scale per
// axis (applied to the deltas too) and a rigid motion (left to the poses,
// so that the model keeps the generic model's frame), then each shape from
// the frames that use it.  The ridge term pulls each field to zero, i.e. the result
// towards the generic model (deformation transfer).  Poses and fields are
// re-estimated in turn.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FACE_PERSONALIZE_H_
#define LIPKIT_FACE_PERSONALIZE_H_

#include <string>
#include <vector>

#include "face/face-tracker.h"
#include "face/synth-data.h"

namespace lipkit {

struct PersonalizeOptions {
  float rbf_spacing = 15.0f;    ///< mm between basis centres
  float neutral_ridge = 10.0f;  ///< weight of ||coefficients||^2, neutral
  float delta_ridge = 100.0f; ///< same for each blendshape correction
  int32 iterations = 3;         ///< pose / shape alternations
  int32 frame_stride = 2;       ///< use every N-th depth frame
  bool fit_scale = true;        ///< a scale per axis first, then the smooth field
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// One example sequence: its directory and the known weights of every
/// frame (T x n).
struct ExpressionExample {
  std::string key, dir;
  MatrixF weights;
};

/// Personalises `generic` to the examples; writes the result to `subject`.
void PersonalizeModel(const BlendshapeModel &generic, const std::vector<ExpressionExample> &ex,
                      const PersonalizeOptions &opts, const TrackerOptions &topts,
                      BlendshapeModel *subject);

/// RMS vertex distance (mm) between two models' neutrals, and between their
/// deltas of the shapes listed in `shapes` (all if empty).  With
/// `rigid_align`, a's neutral is first rigidly aligned to b's (least
/// squares): the data fix a face only up to the head pose, so a rigid offset
/// of the whole neutral is not an error of shape.
void ModelDistance(const BlendshapeModel &a, const BlendshapeModel &b,
                   const std::vector<int32> &shapes, bool rigid_align, double *neutral_rms,
                   double *delta_rms);

}  // namespace lipkit

#endif  // LIPKIT_FACE_PERSONALIZE_H_
