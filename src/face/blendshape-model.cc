// face/blendshape-model.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/blendshape-model.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "base/log.h"
#include "matrix/kaldi-matrix.h"
#include "util/file-utils.h"
#include "util/io-funcs.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

void BlendshapeModel::SetMesh(const MatrixF &neutral,
                              const std::vector<Triangle> &tris) {
  neutral_ = neutral;
  tris_ = tris;
}

void BlendshapeModel::SetShapes(const MatrixF &deltas,
                                const std::vector<std::string> &names) {
  deltas_ = deltas;
  names_ = names;
}

void BlendshapeModel::SetLandmarks(const std::vector<int32> &landmarks) {
  landmarks_ = landmarks;
}

void BlendshapeModel::SetColors(const MatrixF &colors) { colors_ = colors; }

void BlendshapeModel::Evaluate(const VectorF &x, MatrixF *verts) const {
  LK_ASSERT(x.size() == NumShapes());
  VectorF flat = deltas_ * x;
  verts->resize(NumVertices(), 3);
  for (int32 i = 0; i < NumVertices(); ++i)
    for (int c = 0; c < 3; ++c)
      (*verts)(i, c) = neutral_(i, c) + flat(3 * i + c);
}

int32 BlendshapeModel::ShapeIndex(const std::string &name) const {
  for (std::size_t k = 0; k < names_.size(); ++k)
    if (names_[k] == name) return static_cast<int32>(k);
  return -1;
}

void BlendshapeModel::Check() const {
  int32 nv = NumVertices();
  if (nv < 3 || neutral_.cols() != 3)
    LK_ERR << "blendshape model: neutral mesh must be V x 3 with V >= 3, got "
           << neutral_.rows() << " x " << neutral_.cols();
  if (deltas_.rows() != 3 * nv && deltas_.size() != 0)
    LK_ERR << "blendshape model: deltas have " << deltas_.rows()
           << " rows, expected 3 * " << nv;
  if (static_cast<int32>(names_.size()) != NumShapes())
    LK_ERR << "blendshape model: " << names_.size() << " names for "
           << NumShapes() << " shapes";
  std::set<std::string> seen;
  for (const std::string &n : names_)
    if (!seen.insert(n).second)
      LK_ERR << "blendshape model: duplicate shape name " << n;
  if (tris_.empty()) LK_ERR << "blendshape model: no triangles";
  for (const Triangle &t : tris_)
    for (int32 k : t)
      if (k < 0 || k >= nv)
        LK_ERR << "blendshape model: triangle index " << k
               << " out of range [0, " << nv << ")";
  for (int32 k : landmarks_)
    if (k < 0 || k >= nv)
      LK_ERR << "blendshape model: landmark index " << k
             << " out of range [0, " << nv << ")";
  if (colors_.size() != 0 && (colors_.rows() != nv || colors_.cols() != 3))
    LK_ERR << "blendshape model: colours must be V x 3";
  if (!neutral_.allFinite() || !deltas_.allFinite() || !colors_.allFinite())
    LK_ERR << "blendshape model: non-finite values";
}

void BlendshapeModel::Write(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "<BlendshapeModel>");
  WriteToken(os, binary, "<Version>");
  WriteBasicType(os, binary, static_cast<int32>(1));
  WriteToken(os, binary, "<Names>");
  WriteBasicType(os, binary, NumShapes());
  for (const std::string &n : names_) WriteToken(os, binary, n);
  WriteToken(os, binary, "<Neutral>");
  WriteKaldiMatrix(os, binary, neutral_);
  WriteToken(os, binary, "<Deltas>");
  WriteKaldiMatrix(os, binary, deltas_);
  WriteToken(os, binary, "<Triangles>");
  std::vector<int32> flat;
  flat.reserve(3 * tris_.size());
  for (const Triangle &t : tris_) flat.insert(flat.end(), t.begin(), t.end());
  WriteIntegerVector(os, binary, flat);
  WriteToken(os, binary, "<Landmarks>");
  WriteIntegerVector(os, binary, landmarks_);
  WriteToken(os, binary, "<Colors>");
  WriteKaldiMatrix(os, binary, colors_);
  WriteToken(os, binary, "</BlendshapeModel>");
}

void BlendshapeModel::Read(std::istream &is, bool binary) {
  ExpectToken(is, binary, "<BlendshapeModel>");
  ExpectToken(is, binary, "<Version>");
  int32 version;
  ReadBasicType(is, binary, &version);
  if (version != 1)
    LK_ERR << "blendshape model: version " << version
           << " is not supported (expected 1)";
  ExpectToken(is, binary, "<Names>");
  int32 n;
  ReadBasicType(is, binary, &n);
  if (n < 0 || n > 100000) LK_ERR << "blendshape model: bad shape count " << n;
  names_.resize(n);
  for (auto &name : names_) ReadToken(is, binary, &name);
  ExpectToken(is, binary, "<Neutral>");
  ReadKaldiMatrix(is, binary, &neutral_);
  ExpectToken(is, binary, "<Deltas>");
  ReadKaldiMatrix(is, binary, &deltas_);
  if (deltas_.size() == 0) deltas_.resize(3 * neutral_.rows(), 0);
  ExpectToken(is, binary, "<Triangles>");
  std::vector<int32> flat;
  ReadIntegerVector(is, binary, &flat);
  if (flat.size() % 3 != 0)
    LK_ERR << "blendshape model: triangle list length " << flat.size()
           << " is not a multiple of 3";
  tris_.resize(flat.size() / 3);
  for (std::size_t i = 0; i < tris_.size(); ++i)
    tris_[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  ExpectToken(is, binary, "<Landmarks>");
  ReadIntegerVector(is, binary, &landmarks_);
  ExpectToken(is, binary, "<Colors>");
  ReadKaldiMatrix(is, binary, &colors_);
  ExpectToken(is, binary, "</BlendshapeModel>");
  Check();
}

namespace {

void WriteTextFile(const std::string &filename, const std::string &text) {
  WriteFileAtomic(filename, text);
}

}  // namespace

void ReadBlendshapeModel(const std::string &rxfilename, BlendshapeModel *m) {
  if (IsDirectory(rxfilename)) {
    ReadObjRig(rxfilename, m);
    return;
  }
  bool binary;
  Input in(rxfilename, &binary);
  try {
    m->Read(in.Stream(), binary);
  } catch (const Error &e) {
    LK_ERR << "reading blendshape model " << PrintableRxfilename(rxfilename)
           << ": " << e.message();
  }
}

void WriteBlendshapeModel(const std::string &filename, bool binary,
                          const BlendshapeModel &m) {
  m.Check();
  WriteKaldiObjectAtomic(filename, binary, [&](std::ostream &os) { m.Write(os, binary); });
}

void ReadObj(const std::string &filename, MatrixF *verts, MatrixF *colors,
             std::vector<Triangle> *tris) {
  std::ifstream is(filename);
  if (!is) LK_ERR << "could not open OBJ file " << filename;
  std::vector<float> pos, col;
  tris->clear();
  std::string line;
  int64 lineno = 0;
  bool any_color = false, all_color = true;
  while (std::getline(is, line)) {
    ++lineno;
    std::vector<std::string> f;
    SplitStringToVector(line, " \t\r", true, &f);
    if (f.empty() || f[0][0] == '#') continue;
    if (f[0] == "v") {
      if (f.size() != 4 && f.size() != 7)
        LK_ERR << "OBJ " << filename << " line " << lineno
               << ": expected \"v x y z\" or \"v x y z r g b\"";
      float val[6];
      for (std::size_t k = 1; k < f.size(); ++k)
        if (!ConvertStringToReal(f[k], &val[k - 1]))
          LK_ERR << "OBJ " << filename << " line " << lineno
                 << ": bad number \"" << f[k] << "\"";
      pos.insert(pos.end(), val, val + 3);
      if (f.size() == 7) {
        any_color = true;
        col.insert(col.end(), val + 3, val + 6);
      } else {
        all_color = false;
        col.insert(col.end(), 3, 0.0f);
      }
    } else if (f[0] == "f") {
      if (f.size() < 4)
        LK_ERR << "OBJ " << filename << " line " << lineno
               << ": a face needs at least 3 vertices";
      std::vector<int32> idx;
      for (std::size_t k = 1; k < f.size(); ++k) {
        // "7", "7/1", "7//3", "7/1/3": the vertex index comes first.
        std::string s = f[k].substr(0, f[k].find('/'));
        int32 i;
        if (!ConvertStringToInteger(s, &i) || i == 0)
          LK_ERR << "OBJ " << filename << " line " << lineno
                 << ": bad face index \"" << f[k] << "\"";
        int32 nv = static_cast<int32>(pos.size() / 3);
        i = i > 0 ? i - 1 : nv + i;  // negative indices are relative
        if (i < 0) LK_ERR << "OBJ " << filename << " line " << lineno
                          << ": face index out of range";
        idx.push_back(i);
      }
      for (std::size_t k = 1; k + 1 < idx.size(); ++k)
        tris->push_back({idx[0], idx[k], idx[k + 1]});
    }
    // vt, vn, g, o, s, usemtl, mtllib: not part of the rig's geometry.
  }
  int32 nv = static_cast<int32>(pos.size() / 3);
  for (const Triangle &t : *tris)
    for (int32 k : t)
      if (k >= nv)
        LK_ERR << "OBJ " << filename << ": face index " << k + 1
               << " beyond the " << nv << " vertices";
  verts->resize(nv, 3);
  for (int32 i = 0; i < nv; ++i)
    for (int c = 0; c < 3; ++c) (*verts)(i, c) = pos[3 * i + c];
  if (any_color && all_color) {
    colors->resize(nv, 3);
    for (int32 i = 0; i < nv; ++i)
      for (int c = 0; c < 3; ++c) (*colors)(i, c) = col[3 * i + c];
  } else {
    colors->resize(0, 0);
  }
}

void WriteObj(const std::string &filename, const MatrixF &verts,
              const MatrixF &colors, const std::vector<Triangle> &tris) {
  std::ostringstream os;
  os.precision(7);
  os << "# lipkit blendshape rig mesh: " << verts.rows() << " vertices, "
     << tris.size() << " triangles, mm\n";
  bool col = colors.rows() == verts.rows() && colors.cols() == 3;
  for (int32 i = 0; i < verts.rows(); ++i) {
    os << "v " << verts(i, 0) << ' ' << verts(i, 1) << ' ' << verts(i, 2);
    if (col) os << ' ' << colors(i, 0) << ' ' << colors(i, 1) << ' ' << colors(i, 2);
    os << '\n';
  }
  for (const Triangle &t : tris)
    os << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  WriteTextFile(filename, os.str());
}

void ReadNamesFile(const std::string &rxfilename,
                   std::vector<std::string> *names) {
  std::istringstream is(ReadWholeFile(rxfilename));
  names->clear();
  std::set<std::string> seen;
  std::string line;
  int32 lineno = 0;
  while (std::getline(is, line)) {
    ++lineno;
    std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    Trim(&line);
    if (line.empty()) continue;
    if (!IsToken(line))
      LK_ERR << "names file " << PrintableRxfilename(rxfilename) << " line "
             << lineno << ": expected one name, got \"" << line << "\"";
    if (!seen.insert(line).second)
      LK_ERR << "names file " << PrintableRxfilename(rxfilename) << " line "
             << lineno << ": duplicate name " << line;
    names->push_back(line);
  }
  if (names->empty())
    LK_ERR << "names file " << PrintableRxfilename(rxfilename) << " is empty";
}

void WriteObjRig(const std::string &dir, const BlendshapeModel &m) {
  m.Check();
  MakeDirectories(dir + "/shapes");
  WriteObj(dir + "/neutral.obj", m.Neutral(), m.Colors(), m.Triangles());
  MatrixF empty, shape(m.NumVertices(), 3);
  std::ostringstream names;
  for (int32 k = 0; k < m.NumShapes(); ++k) {
    for (int32 i = 0; i < m.NumVertices(); ++i)
      for (int c = 0; c < 3; ++c)
        shape(i, c) = m.Neutral()(i, c) + m.Deltas()(3 * i + c, k);
    WriteObj(dir + "/shapes/" + m.Names()[k] + ".obj", shape, empty,
             m.Triangles());
    names << m.Names()[k] << '\n';
  }
  WriteTextFile(dir + "/bsc_names.txt", names.str());
  std::ostringstream lm;
  for (int32 k : m.Landmarks()) lm << k << '\n';
  WriteTextFile(dir + "/landmarks.txt", lm.str());
}

void ReadObjRig(const std::string &dir, BlendshapeModel *m) {
  MatrixF neutral, colors, shape, dummy;
  std::vector<Triangle> tris, shape_tris;
  ReadObj(dir + "/neutral.obj", &neutral, &colors, &tris);
  std::vector<std::string> names;
  ReadNamesFile(dir + "/bsc_names.txt", &names);
  int32 nv = static_cast<int32>(neutral.rows());
  MatrixF deltas(3 * nv, names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    std::string f = dir + "/shapes/" + names[k] + ".obj";
    ReadObj(f, &shape, &dummy, &shape_tris);
    if (shape.rows() != nv)
      LK_ERR << "OBJ rig " << dir << ": " << f << " has " << shape.rows()
             << " vertices, the neutral has " << nv;
    for (int32 i = 0; i < nv; ++i)
      for (int c = 0; c < 3; ++c)
        deltas(3 * i + c, k) = shape(i, c) - neutral(i, c);
  }
  std::vector<int32> lms;
  std::string lmfile = dir + "/landmarks.txt";
  if (FileExists(lmfile)) {
    std::istringstream is(ReadWholeFile(lmfile));
    std::string tok;
    while (is >> tok) {
      int32 i;
      if (!ConvertStringToInteger(tok, &i))
        LK_ERR << "landmark file " << lmfile << ": bad index \"" << tok << "\"";
      lms.push_back(i);
    }
  }
  m->SetMesh(neutral, tris);
  m->SetShapes(deltas, names);
  m->SetLandmarks(lms);
  m->SetColors(colors);
  try {
    m->Check();
  } catch (const Error &e) {
    LK_ERR << "OBJ rig " << dir << ": " << e.message();
  }
}

}  // namespace lipkit
