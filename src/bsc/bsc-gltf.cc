// bsc/bsc-gltf.cc
//
// The JSON chunk is written with nlohmann::json (Debian's nlohmann-json3-dev):
// correct string escaping and numbers that read back to the same value, so
// accessor bounds equal the float data exactly, as the validator demands.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-gltf.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "base/log.h"
#include "face/geometry.h"

namespace lipkit {

namespace {

constexpr uint32 kGlbMagic = 0x46546C67;      // "glTF"
constexpr uint32 kChunkJson = 0x4E4F534A;     // "JSON"
constexpr uint32 kChunkBin = 0x004E4942;      // "BIN\0"
constexpr int32 kArrayBuffer = 34962;         // vertex attributes
constexpr int32 kElementArrayBuffer = 34963;  // indices
constexpr int32 kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;

// Bytes are assembled explicitly so that the file is little-endian whatever
// the host's byte order.
void AppendU32(uint32 v, std::string *out) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void AppendU16(uint32 v, std::string *out) {
  out->push_back(static_cast<char>(v & 0xff));
  out->push_back(static_cast<char>((v >> 8) & 0xff));
}
void AppendF32(float f, std::string *out) {
  uint32 u;
  std::memcpy(&u, &f, 4);
  AppendU32(u, out);
}
uint32 ReadU32(const std::string &s, size_t at) {
  uint32 v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<uint32>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  return v;
}
void PadTo4(char fill, std::string *s) {
  while (s->size() % 4 != 0) s->push_back(fill);
}

// Bytes of a V x 3 float matrix, row by row.
std::string Vec3Bytes(const MatrixF &m) {
  std::string b;
  b.reserve(m.size() * 4);
  for (int64 i = 0; i < m.rows(); ++i)
    for (int c = 0; c < 3; ++c) AppendF32(m(i, c), &b);
  return b;
}

// Unit normals; a vertex no triangle reaches (zero normal) gets `fallback`'s
// row, or +z, because glTF requires every NORMAL to be unit length.
void UnitNormals(const MatrixF &verts, const std::vector<Triangle> &tris,
                 const MatrixF *fallback, MatrixF *normals) {
  ComputeVertexNormals(verts, tris, normals);
  for (int64 i = 0; i < normals->rows(); ++i) {
    if (normals->row(i).squaredNorm() > 0.5f) continue;
    if (fallback != nullptr)
      normals->row(i) = fallback->row(i);
    else
      normals->row(i) << 0.0f, 0.0f, 1.0f;
  }
}

}  // namespace

void GltfExportOptions::Register(OptionsItf *opts) {
  opts->Register("gltf-unit-scale", &unit_scale,
                 "glTF: metres per model unit (the models are in mm)");
  opts->Register("gltf-normals", &normals,
                 "glTF: write vertex normals and their morph-target deltas");
  opts->Register("gltf-sparse-targets", &sparse_targets,
                 "glTF: store morph-target deltas as sparse accessors (only "
                 "the vertices a shape moves; smaller files)");
}

void GltfExportOptions::Validate() const {
  if (!(unit_scale > 0) || !std::isfinite(unit_scale))
    LK_ERR << "--gltf-unit-scale must be > 0, got " << unit_scale;
}

std::string GltfExportOptions::ToString() const {
  std::ostringstream os;
  os << "gltf-unit-scale=" << unit_scale
     << " gltf-normals=" << (normals ? "true" : "false")
     << " gltf-sparse-targets=" << (sparse_targets ? "true" : "false");
  return os.str();
}

std::vector<int32> MapBscNamesToModel(const BscNames &names,
                                      const BlendshapeModel &model,
                                      const std::string &model_source) {
  std::vector<int32> map;
  if (names.Dim() == 0) {
    for (int32 k = 0; k < model.NumShapes(); ++k) map.push_back(k);
    return map;
  }
  std::vector<std::string> unknown;
  for (const std::string &n : names.Names()) {
    int32 k = model.ShapeIndex(n);
    if (k < 0) unknown.push_back(n);
    map.push_back(k);
  }
  if (!unknown.empty()) {
    std::ostringstream os;
    for (size_t i = 0; i < unknown.size(); ++i)
      os << (i ? ", " : "") << unknown[i];
    LK_ERR << "unknown blendshape names in " << names.Source() << " ("
           << names.Dim() << " names), not shapes of model " << model_source
           << " (" << model.NumShapes() << " shapes): " << os.str();
  }
  return map;
}

float SrgbToLinear(float c) {
  const double x = std::min(1.0, std::max(0.0, static_cast<double>(c)));
  return static_cast<float>(x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4));
}

void MakeGltfAnimation(const MatrixF &bsc,
                       const BscNames &names,
                       const std::vector<int32> &column_to_shape,
                       int32 num_shapes, double frame_rate, double start_time,
                       double duration, GltfAnimation *anim) {
  LK_ASSERT(frame_rate > 0 && num_shapes > 0);
  const int64 num_frames = bsc.rows();
  if (num_frames == 0) LK_ERR << "no frames";
  if (bsc.cols() != static_cast<int64>(column_to_shape.size())) {
    if (names.Dim() == 0)
      LK_ERR << bsc.cols()
             << " columns, but the model has " << column_to_shape.size()
             << " shapes (give --names to say which shapes the columns are)";
    LK_ERR << bsc.cols() << " columns, but "
           << names.Source() << " has " << names.Dim() << " names";
  }
  for (int64 t = 0; t < num_frames; ++t)
    for (int64 j = 0; j < bsc.cols(); ++j)
      if (!std::isfinite(bsc(t, j)))
        LK_ERR << "non-finite value " << bsc(t, j)
               << " at frame " << t << ", column " << j << " ("
               << (names.Dim() ? names.Name(j) : std::string("shape ") +
                                                     std::to_string(j))
               << ")";
  const double last = (num_frames - 1) / frame_rate;
  if (duration > 0 && last > duration + 1.0 / frame_rate + 1e-9)
    LK_ERR << num_frames << " frames at "
           << frame_rate << " fps run to " << last
           << " s, more than one frame past the audio's duration "
           << duration << " s";
  std::vector<float> &times = anim->times;
  times.clear();
  for (int64 t = 0; t < num_frames; ++t) {
    times.push_back(static_cast<float>(start_time + t / frame_rate));
    if (t > 0 && !(times[t] > times[t - 1]))
      LK_ERR << "frame times " << times[t - 1] << " and "
             << times[t] << " s are equal in single precision (glTF); "
             << "--start-time " << start_time << " is too large";
  }
  bool end_key = false;
  {
    const double clip = duration > 0 ? duration : num_frames / frame_rate;
    float end = static_cast<float>(start_time + clip);
    if (end > times.back()) {
      times.push_back(end);
      end_key = true;
    }
  }
  anim->weights.setZero(times.size(), num_shapes);
  for (int64 j = 0; j < bsc.cols(); ++j) {
    const int32 k = column_to_shape[j];
    LK_ASSERT(k >= 0 && k < num_shapes);
    anim->weights.col(k).head(num_frames) = bsc.col(j);
  }
  if (end_key) anim->weights.row(num_frames) = anim->weights.row(num_frames - 1);
}

size_t GltfFaceWriter::AddView(const std::string &bytes, int32 target) {
  LK_ASSERT(mesh_bin_.size() % 4 == 0);
  views_.push_back(View{mesh_bin_.size(), bytes.size(), target});
  mesh_bin_ += bytes;
  PadTo4('\0', &mesh_bin_);
  return views_.size() - 1;
}

GltfFaceWriter::TargetData GltfFaceWriter::AddTarget(const MatrixF &values) {
  TargetData d;
  if (!opts_.sparse_targets) {
    d.view = AddView(Vec3Bytes(values), kArrayBuffer);
    return d;
  }
  std::string idx, val;
  for (int32 i = 0; i < num_vertices_; ++i) {
    if (values(i, 0) == 0 && values(i, 1) == 0 && values(i, 2) == 0) continue;
    if (index_uint32_)
      AppendU32(static_cast<uint32>(i), &idx);
    else
      AppendU16(static_cast<uint32>(i), &idx);
    for (int c = 0; c < 3; ++c) AppendF32(values(i, c), &val);
    ++d.sparse_count;
  }
  // Sparse views carry no target: they are not vertex buffers themselves.
  if (d.sparse_count > 0) {
    d.view_indices = AddView(idx, 0);
    d.view_values = AddView(val, 0);
  }
  return d;
}

GltfFaceWriter::GltfFaceWriter(const BlendshapeModel &model,
                               const GltfExportOptions &opts)
    : opts_(opts) {
  opts_.Validate();
  model.Check();
  if (model.NumShapes() == 0) LK_ERR << "the face model has no blendshapes";
  num_vertices_ = model.NumVertices();
  target_names_ = model.Names();
  const float s = static_cast<float>(opts_.unit_scale);
  const std::vector<Triangle> &tris = model.Triangles();

  // Neutral positions in metres, and their bounds (required by the spec).
  MatrixF pos = model.Neutral() * s;
  for (int c = 0; c < 3; ++c) {
    pos_min_[c] = pos.col(c).minCoeff();
    pos_max_[c] = pos.col(c).maxCoeff();
  }
  view_pos_ = AddView(Vec3Bytes(pos), kArrayBuffer);
  MatrixF nrm0;
  if (opts_.normals) {
    UnitNormals(model.Neutral(), tris, nullptr, &nrm0);
    view_nrm_ = AddView(Vec3Bytes(nrm0), kArrayBuffer);
  }
  if (model.Colors().size() != 0) {
    has_colors_ = true;
    // The model's colours are sRGB; COLOR_0 is linear.
    MatrixF col = model.Colors().unaryExpr([](float c) { return SrgbToLinear(c); });
    view_col_ = AddView(Vec3Bytes(col), kArrayBuffer);
  }
  // 16-bit indices when they fit (65535 is the primitive-restart value,
  // which glTF forbids as an index).
  index_uint32_ = num_vertices_ > 65535;
  num_indices_ = static_cast<int32>(3 * tris.size());
  {
    std::string b;
    for (const Triangle &t : tris)
      for (int32 k : t) {
        if (index_uint32_)
          AppendU32(static_cast<uint32>(k), &b);
        else
          AppendU16(static_cast<uint32>(k), &b);
      }
    view_idx_ = AddView(b, kElementArrayBuffer);
  }
  // Morph targets: position deltas (metres) with their bounds, and normal
  // deltas, the normal of the mesh at weight 1 minus the neutral normal.
  for (int32 k = 0; k < model.NumShapes(); ++k) {
    MatrixF d(num_vertices_, 3);
    for (int32 i = 0; i < num_vertices_; ++i)
      for (int c = 0; c < 3; ++c) d(i, c) = model.Deltas()(3 * i + c, k);
    MatrixF ds = d * s;
    std::array<float, 6> b;
    for (int c = 0; c < 3; ++c) {
      b[c] = ds.col(c).minCoeff();
      b[3 + c] = ds.col(c).maxCoeff();
    }
    target_bounds_.push_back(b);
    target_pos_.push_back(AddTarget(ds));
    if (opts_.normals) {
      MatrixF moved = model.Neutral() + d, nrm;
      UnitNormals(moved, tris, &nrm0, &nrm);
      target_nrm_.push_back(AddTarget(nrm - nrm0));
    }
  }
}

std::string GltfFaceWriter::MakeGlb(const std::string &name,
                                    const GltfAnimation &anim) const {
  using nlohmann::ordered_json;
  const int32 n = NumTargets();
  const int64 num_keys = static_cast<int64>(anim.times.size());
  LK_ASSERT(num_keys > 0 && anim.weights.rows() == num_keys &&
            anim.weights.cols() == n);

  std::string bin = mesh_bin_;
  std::vector<View> views = views_;
  auto add_view = [&bin, &views](const std::string &bytes) {
    views.push_back(View{bin.size(), bytes.size(), 0});
    bin += bytes;
    PadTo4('\0', &bin);
    return static_cast<int32>(views.size() - 1);
  };
  std::string b;
  for (float t : anim.times) AppendF32(t, &b);
  const int32 view_times = add_view(b);
  b.clear();
  for (int64 t = 0; t < num_keys; ++t)
    for (int32 k = 0; k < n; ++k) AppendF32(anim.weights(t, k), &b);
  const int32 view_weights = add_view(b);

  ordered_json accessors = ordered_json::array();
  auto vec3 = [&accessors](int32 view, int32 count) {
    accessors.push_back({{"bufferView", view},
                         {"componentType", kFloat},
                         {"count", count},
                         {"type", "VEC3"}});
    return static_cast<int32>(accessors.size() - 1);
  };
  auto bounds = [&accessors](const float *mn, const float *mx) {
    // float -> double is exact, and nlohmann prints doubles so that they
    // read back to the same value: the bounds equal the data bit for bit.
    accessors.back()["min"] = {static_cast<double>(mn[0]),
                               static_cast<double>(mn[1]),
                               static_cast<double>(mn[2])};
    accessors.back()["max"] = {static_cast<double>(mx[0]),
                               static_cast<double>(mx[1]),
                               static_cast<double>(mx[2])};
  };
  ordered_json attributes;
  attributes["POSITION"] = vec3(view_pos_, num_vertices_);
  bounds(pos_min_, pos_max_);
  if (opts_.normals) attributes["NORMAL"] = vec3(view_nrm_, num_vertices_);
  if (has_colors_) attributes["COLOR_0"] = vec3(view_col_, num_vertices_);
  accessors.push_back(
      {{"bufferView", view_idx_},
       {"componentType", index_uint32_ ? kUnsignedInt : kUnsignedShort},
       {"count", num_indices_},
       {"type", "SCALAR"}});
  const int32 acc_indices = static_cast<int32>(accessors.size() - 1);
  // A morph target's accessor: dense, sparse over implicit zeros, or (no
  // vertex moves) implicit zeros alone, which the spec allows.
  const int32 sparse_index_type = index_uint32_ ? kUnsignedInt : kUnsignedShort;
  auto target = [&](const TargetData &d) {
    if (d.view >= 0) return vec3(d.view, num_vertices_);
    ordered_json a = {{"componentType", kFloat},
                      {"count", num_vertices_},
                      {"type", "VEC3"}};
    if (d.sparse_count > 0)
      a["sparse"] = {{"count", d.sparse_count},
                     {"indices",
                      {{"bufferView", d.view_indices},
                       {"componentType", sparse_index_type}}},
                     {"values", {{"bufferView", d.view_values}}}};
    accessors.push_back(a);
    return static_cast<int32>(accessors.size() - 1);
  };
  ordered_json targets = ordered_json::array();
  for (int32 k = 0; k < n; ++k) {
    ordered_json t;
    t["POSITION"] = target(target_pos_[k]);
    bounds(&target_bounds_[k][0], &target_bounds_[k][3]);
    if (opts_.normals) t["NORMAL"] = target(target_nrm_[k]);
    targets.push_back(t);
  }
  accessors.push_back({{"bufferView", view_times},
                       {"componentType", kFloat},
                       {"count", num_keys},
                       {"type", "SCALAR"},
                       {"min", {static_cast<double>(anim.times.front())}},
                       {"max", {static_cast<double>(anim.times.back())}}});
  const int32 acc_times = static_cast<int32>(accessors.size() - 1);
  accessors.push_back({{"bufferView", view_weights},
                       {"componentType", kFloat},
                       {"count", num_keys * n},
                       {"type", "SCALAR"}});
  const int32 acc_weights = static_cast<int32>(accessors.size() - 1);

  ordered_json buffer_views = ordered_json::array();
  for (const View &v : views) {
    ordered_json j = {{"buffer", 0}, {"byteOffset", v.offset},
                      {"byteLength", v.length}};
    if (v.target != 0) j["target"] = v.target;
    buffer_views.push_back(j);
  }

  ordered_json primitive = {{"attributes", attributes},
                            {"indices", acc_indices},
                            {"material", 0},
                            {"mode", 4},
                            {"targets", targets}};
  ordered_json mesh = {{"name", "face"},
                       {"primitives", ordered_json::array({primitive})},
                       {"weights", std::vector<double>(n, 0.0)},
                       {"extras", {{"targetNames", target_names_}}}};
  // Without albedo the base colour is a skin tone; with it, COLOR_0 gives
  // the colour and the factor stays white.
  // The skin tone is sRGB (0.8, 0.62, 0.53); the factor is linear.
  std::vector<double> base = has_colors_ ? std::vector<double>{1, 1, 1, 1}
                                         : std::vector<double>{SrgbToLinear(0.8f), SrgbToLinear(0.62f),
                                                               SrgbToLinear(0.53f), 1};
  ordered_json material = {
      {"name", "skin"},
      {"pbrMetallicRoughness",
       {{"baseColorFactor", base}, {"metallicFactor", 0.0},
        {"roughnessFactor", 0.6}}}};
  ordered_json animation = {
      {"name", name},
      {"channels",
       ordered_json::array(
           {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})},
      {"samplers", ordered_json::array({{{"input", acc_times},
                                         {"interpolation", "LINEAR"},
                                         {"output", acc_weights}}})}};

  ordered_json gltf;
  gltf["asset"] = {{"version", "2.0"}, {"generator", "lipkit bsc-export"}};
  gltf["scene"] = 0;
  gltf["scenes"] = ordered_json::array({{{"name", name}, {"nodes", {0}}}});
  gltf["nodes"] = ordered_json::array({{{"name", name}, {"mesh", 0}}});
  gltf["meshes"] = ordered_json::array({mesh});
  gltf["materials"] = ordered_json::array({material});
  gltf["animations"] = ordered_json::array({animation});
  gltf["accessors"] = accessors;
  gltf["bufferViews"] = buffer_views;
  gltf["buffers"] = ordered_json::array({{{"byteLength", bin.size()}}});

  // Kaldi keys are bytes; one that is not UTF-8 gets U+FFFD rather than
  // failing the export (JSON must be UTF-8).
  std::string json =
      gltf.dump(-1, ' ', false, ordered_json::error_handler_t::replace);
  PadTo4(' ', &json);
  LK_ASSERT(bin.size() % 4 == 0);
  std::string glb;
  const uint64 total = 12 + 8 + json.size() + 8 + bin.size();
  if (total > std::numeric_limits<uint32>::max())
    LK_ERR << "'" << name << "': the .glb would be " << total
           << " bytes, over glTF's 4 GiB limit";
  glb.reserve(total);
  AppendU32(kGlbMagic, &glb);
  AppendU32(2, &glb);
  AppendU32(static_cast<uint32>(total), &glb);
  AppendU32(static_cast<uint32>(json.size()), &glb);
  AppendU32(kChunkJson, &glb);
  glb += json;
  AppendU32(static_cast<uint32>(bin.size()), &glb);
  AppendU32(kChunkBin, &glb);
  glb += bin;
  return glb;
}

void ParseGlb(const std::string &glb, const std::string &source,
              std::string *json, std::string *bin) {
  if (glb.size() < 20)
    LK_ERR << source << ": " << glb.size() << " bytes, too short for a .glb";
  if (ReadU32(glb, 0) != kGlbMagic) LK_ERR << source << ": no glTF magic";
  if (ReadU32(glb, 4) != 2)
    LK_ERR << source << ": GLB version " << ReadU32(glb, 4) << ", expected 2";
  if (ReadU32(glb, 8) != glb.size())
    LK_ERR << source << ": header says " << ReadU32(glb, 8) << " bytes, the data has "
           << glb.size();
  size_t at = 12;
  int chunk = 0;
  json->clear();
  bin->clear();
  while (at < glb.size()) {
    if (at + 8 > glb.size()) LK_ERR << source << ": truncated chunk header";
    const uint32 len = ReadU32(glb, at), type = ReadU32(glb, at + 4);
    if (len % 4 != 0)
      LK_ERR << source << ": chunk " << chunk << " length " << len
             << " is not a multiple of 4";
    if (at + 8 + len > glb.size())
      LK_ERR << source << ": chunk " << chunk << " runs past the end";
    std::string data = glb.substr(at + 8, len);
    if (chunk == 0) {
      if (type != kChunkJson) LK_ERR << source << ": first chunk is not JSON";
      // Padding is spaces; anything after the closing brace must be one.
      size_t end = data.find_last_not_of(' ');
      if (end == std::string::npos || data[end] != '}')
        LK_ERR << source << ": JSON chunk does not end with '}' and spaces";
      *json = data;
    } else if (chunk == 1) {
      if (type != kChunkBin) LK_ERR << source << ": second chunk is not BIN";
      *bin = data;
    } else {
      LK_ERR << source << ": more than two chunks";
    }
    at += 8 + len;
    ++chunk;
  }
  if (chunk == 0) LK_ERR << source << ": no JSON chunk";
}

}  // namespace lipkit
