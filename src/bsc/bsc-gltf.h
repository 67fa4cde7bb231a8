// bsc/bsc-gltf.h -- BSC curves on a face model as glTF 2.0 binary (.glb).
//
// One .glb holds one utterance: the model's neutral mesh (POSITION, NORMAL,
// COLOR_0 when the model has albedo, triangle indices), every blendshape as
// a morph target (POSITION deltas and NORMAL deltas), the ARKit names in
// mesh.extras.targetNames (the convention Blender, three.js and Babylon.js
// read), and one animation whose single channel drives the node's "weights"
// with LINEAR interpolation: key k at times[k] holds the weights of all
// morph targets.  glTF's axes are the model's (x right, y up, z towards the
// viewer); its unit is the metre, so model millimetres are scaled by
// GltfExportOptions::unit_scale (0.001).
//
// The container follows the glTF 2.0 specification, section 4.4: a 12-byte
// header (magic "glTF", version 2, total length), a JSON chunk padded with
// spaces to 4 bytes and a BIN chunk padded with zeros; every accessor
// starts on a 4-byte boundary of the buffer.  All numbers are little-endian.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BSC_BSC_GLTF_H_
#define LIPKIT_BSC_BSC_GLTF_H_

#include <array>
#include <string>
#include <vector>

#include "base/types.h"
#include "bsc/bsc-names.h"
#include "face/blendshape-model.h"
#include "matrix/matrix-common.h"
#include "util/options-itf.h"

namespace lipkit {

struct GltfExportOptions {
  double unit_scale = 0.001;  ///< metres per model unit (models are in mm)
  bool normals = true;        ///< write NORMAL and per-target NORMAL deltas
  /// Morph-target deltas as sparse accessors (only the vertices a shape
  /// moves): about 40% smaller files for the generic model.
  bool sparse_targets = false;
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// Column j of a BSC matrix labelled by `names` drives model shape
/// result[j].  With an empty `names` (Dim() == 0) the columns are the
/// model's shapes in the model's order.  Throws, naming `names_source` and
/// `model_source`, when a name is not a shape of the model.
std::vector<int32> MapBscNamesToModel(const BscNames &names,
                                      const BlendshapeModel &model,
                                      const std::string &model_source);

/// The keyframes of one utterance: times in seconds, strictly increasing,
/// and the weights of every model shape at each.
struct GltfAnimation {
  std::vector<float> times;
  MatrixF weights;  ///< times.size() x num_shapes
};

/// The sRGB transfer function undone (IEC 61966-2-1): display value c in
/// [0, 1] to linear light.  A model's vertex colours are sRGB, as bsc-render
/// shows them and as OBJ files and paint tools store them; glTF's COLOR_0 and
/// baseColorFactor are linear, so the exporter converts (without it Blender
/// and three.js show a washed-out face).
float SrgbToLinear(float c);

/// Frame t of `bsc` becomes the key at start_time + t / frame_rate; column
/// j sets shape column_to_shape[j], shapes no column drives stay 0.  A clip
/// of N frames lasts N / frame_rate seconds, as in every export (frame t
/// holds from t / rate to (t + 1) / rate; the JSON's "duration" is the same
/// N / rate): a last key at start_time + N / frame_rate holds the last
/// frame.  With duration > 0 (the audio's length in seconds from
/// start_time) that last key is at start_time + duration instead, unless the
/// frames reach it already.  Throws (the caller names the key) on an empty matrix, a
/// column count other than column_to_shape.size() (naming `names`' source),
/// a non-finite value (naming the frame and the column's name) or frames
/// that run more than one frame past `duration`.
void MakeGltfAnimation(const MatrixF &bsc, const BscNames &names,
                       const std::vector<int32> &column_to_shape,
                       int32 num_shapes, double frame_rate, double start_time,
                       double duration, GltfAnimation *anim);

/// Writes .glb files of one model.  The mesh part of the buffer (positions,
/// normals, colours, indices, morph targets) is built once by the
/// constructor and shared by every utterance.
class GltfFaceWriter {
 public:
  /// Throws when the model has no shapes or fails BlendshapeModel::Check().
  GltfFaceWriter(const BlendshapeModel &model, const GltfExportOptions &opts);

  int32 NumTargets() const { return static_cast<int32>(target_names_.size()); }

  /// The .glb bytes of one utterance; `name` names the scene, node and
  /// animation.  anim.weights must have NumTargets() columns.
  std::string MakeGlb(const std::string &name,
                      const GltfAnimation &anim) const;

 private:
  struct View {
    size_t offset, length;
    int32 target;  // 34962 vertex data, 34963 indices, 0 none
  };
  // One morph-target attribute: a dense view, or (sparse) the vertices it
  // moves; with neither (nothing moves) the accessor is all zeros.
  struct TargetData {
    int32 view = -1;          // dense values
    int32 sparse_count = 0;   // number of vertices listed
    int32 view_indices = -1;  // sparse vertex indices
    int32 view_values = -1;   // sparse values
  };
  size_t AddView(const std::string &bytes, int32 target);
  TargetData AddTarget(const MatrixF &values);

  GltfExportOptions opts_;
  int32 num_vertices_ = 0, num_indices_ = 0;
  bool has_colors_ = false;
  bool index_uint32_ = false;
  std::vector<std::string> target_names_;
  float pos_min_[3], pos_max_[3];
  std::vector<std::array<float, 6>> target_bounds_;  // min xyz, max xyz
  std::string mesh_bin_;  // the mesh views, each padded to 4 bytes
  std::vector<View> views_;
  // View indices of the mesh data.
  int32 view_pos_ = -1, view_nrm_ = -1, view_col_ = -1, view_idx_ = -1;
  std::vector<TargetData> target_pos_, target_nrm_;
};

/// Splits a .glb into its JSON text and BIN chunk, checking the header
/// (magic, version 2, length equal to the data's size), the chunk types,
/// order and lengths (multiples of 4) and the padding.  Throws naming
/// `source` and what is wrong.
void ParseGlb(const std::string &glb, const std::string &source,
              std::string *json, std::string *bin);

}  // namespace lipkit

#endif  // LIPKIT_BSC_BSC_GLTF_H_
