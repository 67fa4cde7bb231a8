// face/blendshape-model.h -- the linear blendshape model v(x) = b0 + B x.
//
// A model holds a triangle mesh (the neutral face b0), n blendshape deltas
// (the columns of B), their names (ARKit order, from a names file), the
// vertex indices of the 2D landmarks, and optional per-vertex albedo.
// It is stored two ways:
//  - a single Kaldi-style object file (binary or text, version token),
//    written atomically;
//  - an OBJ rig directory, the usual exchange format of rigging tools:
//      neutral.obj                the neutral mesh (v, optional v x y z r g b,
//                                 f with 1-based indices)
//      shapes/<name>.obj          one OBJ per blendshape: the full mesh with
//                                 that shape at weight 1 (same vertex order)
//      bsc_names.txt              one name per line: the order of B's columns
//      landmarks.txt              landmark vertex indices, 0-based, one a line
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FACE_BLENDSHAPE_MODEL_H_
#define LIPKIT_FACE_BLENDSHAPE_MODEL_H_

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "face/geometry.h"
#include "matrix/matrix-common.h"

namespace lipkit {

class BlendshapeModel {
 public:
  BlendshapeModel() {}

  int32 NumVertices() const { return static_cast<int32>(neutral_.rows()); }
  int32 NumShapes() const { return static_cast<int32>(deltas_.cols()); }
  int32 NumLandmarks() const { return static_cast<int32>(landmarks_.size()); }

  /// Neutral mesh b0, V x 3 (mm).
  const MatrixF &Neutral() const { return neutral_; }
  MatrixF &Neutral() { return neutral_; }
  /// B, 3V x n: row 3 i + c is coordinate c of vertex i, column k is shape k.
  const MatrixF &Deltas() const { return deltas_; }
  MatrixF &Deltas() { return deltas_; }
  const std::vector<Triangle> &Triangles() const { return tris_; }
  const std::vector<std::string> &Names() const { return names_; }
  const std::vector<int32> &Landmarks() const { return landmarks_; }
  /// Albedo, V x 3 in [0, 1], or empty.
  const MatrixF &Colors() const { return colors_; }

  void SetMesh(const MatrixF &neutral, const std::vector<Triangle> &tris);
  /// deltas: 3V x n; names: n names.
  void SetShapes(const MatrixF &deltas, const std::vector<std::string> &names);
  void SetLandmarks(const std::vector<int32> &landmarks);
  void SetColors(const MatrixF &colors);

  /// v(x) = b0 + B x as a V x 3 mesh; x has NumShapes() entries.
  void Evaluate(const VectorF &x, MatrixF *verts) const;
  /// Index of a shape by name, or -1.
  int32 ShapeIndex(const std::string &name) const;

  /// Throws unless sizes agree, indices are in range and values finite.
  void Check() const;

  void Write(std::ostream &os, bool binary) const;
  void Read(std::istream &is, bool binary);

 private:
  MatrixF neutral_;
  MatrixF deltas_;
  std::vector<Triangle> tris_;
  std::vector<std::string> names_;
  std::vector<int32> landmarks_;
  MatrixF colors_;
};

/// Reads a model: an OBJ rig directory if `rxfilename` is a directory,
/// otherwise a model object file.  Throws naming the file on any problem.
void ReadBlendshapeModel(const std::string &rxfilename, BlendshapeModel *m);
/// Writes a model object file atomically.
void WriteBlendshapeModel(const std::string &filename, bool binary,
                          const BlendshapeModel &m);

/// Writes the OBJ rig directory described above (creating it).
void WriteObjRig(const std::string &dir, const BlendshapeModel &m);
/// Reads an OBJ rig directory; every shape OBJ must have the neutral's
/// vertex count (faces are taken from neutral.obj).
void ReadObjRig(const std::string &dir, BlendshapeModel *m);

/// One OBJ mesh: positions, optional colours (empty if the file has none),
/// triangles (polygons are fanned).  Texture and normal indices are ignored.
void ReadObj(const std::string &filename, MatrixF *verts, MatrixF *colors,
             std::vector<Triangle> *tris);
void WriteObj(const std::string &filename, const MatrixF &verts,
              const MatrixF &colors, const std::vector<Triangle> &tris);

/// Reads a names file (one token per line, '#' comments, no duplicates).
void ReadNamesFile(const std::string &rxfilename,
                   std::vector<std::string> *names);

}  // namespace lipkit

#endif  // LIPKIT_FACE_BLENDSHAPE_MODEL_H_
