// face/generic-model.h -- the procedural generic face model and synthetic
// subjects.
//
// The generic model is built, deterministically, by code: a face surface
// (an ellipsoidal mask with nose, eye sockets, eyes, brows, cheekbones,
// lips, chin and a mouth slit whose lips can part), a mouth cavity behind
// the lips, per-vertex albedo, 78 landmark vertices (jaw contour, brows,
// nose, eyes, pupils and irises, outer and inner lips), and one blendshape per ARKit
// name, each a deformation field over named regions (the jaw rotates about
// a hinge, lip corners are pulled, lids close, ...).  Which shapes are made
// and in what order comes from a names file; a name the generator has no
// field for is an error.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FACE_GENERIC_MODEL_H_
#define LIPKIT_FACE_GENERIC_MODEL_H_

#include <string>
#include <vector>

#include "face/blendshape-model.h"
#include "util/options-itf.h"

namespace lipkit {

struct GenericModelOptions {
  float grid_spacing = 3.5f;  ///< mm between surface vertices
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// Builds the generic model with the shapes named in `names` (in that
/// order).  Throws if a name has no deformation field.
void MakeGenericModel(const std::vector<std::string> &names,
                      const GenericModelOptions &opts, BlendshapeModel *model);

/// The names the generator knows, in ARKit order.
std::vector<std::string> GenericModelShapeNames();

struct SubjectOptions {
  float shape_stddev = 3.0f;   ///< mm, smooth random offsets of the neutral
  float scale_stddev = 0.05f;  ///< relative, per-axis scale of the head
  float delta_stddev = 0.15f;  ///< relative, smooth random gain of each delta
  float delta_offset_stddev = 0.5f;  ///< mm, smooth offsets of each delta
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// A synthetic subject: the generic model with an identity of its own
/// (smooth random offsets of the neutral and of each delta), reproducible
/// from `seed`.
void MakeSyntheticSubject(const BlendshapeModel &generic, uint32 seed,
                          const SubjectOptions &opts, BlendshapeModel *subject);

}  // namespace lipkit

#endif  // LIPKIT_FACE_GENERIC_MODEL_H_
