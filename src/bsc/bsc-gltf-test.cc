// bsc/bsc-gltf-test.cc
//
// Reads the .glb back with an independent parser (byte offsets from the
// spec, JSON through nlohmann) and checks the container, the mesh, the
// morph targets and the animation against the model and the curves.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-gltf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>

#include "base/log.h"
#include "face/geometry.h"

namespace lipkit {
namespace {

using nlohmann::json;

// A flat 10 mm quad in z = 0 (two CCW triangles seen from +z), a fifth
// vertex no triangle uses, and three shapes.
BlendshapeModel QuadModel(bool colors = true) {
  BlendshapeModel m;
  MatrixF v(5, 3);
  v << 0, 0, 0, 10, 0, 0, 0, 10, 0, 10, 10, 0, 20, 20, 20;
  m.SetMesh(v, {{0, 1, 3}, {0, 3, 2}});
  MatrixF d = MatrixF::Zero(15, 3);
  d(3 * 3 + 2, 0) = 5.0f;   // jawOpen lifts vertex 3 by 5 mm
  d(3 * 0 + 0, 1) = -2.0f;  // mouthClose moves vertex 0 left by 2 mm
  m.SetShapes(d, {"jawOpen", "mouthClose", "eyeBlinkLeft"});
  if (colors) m.SetColors(MatrixF::Constant(5, 3, 0.5f));
  return m;
}

uint32 U32(const std::string &s, size_t at) {
  uint32 v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<uint32>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  return v;
}

struct Glb {
  std::string raw, json_text, bin;
  json j;
};

// Splits by the spec's byte layout, independently of ParseGlb.
Glb Split(const std::string &raw) {
  Glb g;
  g.raw = raw;
  EXPECT_GE(raw.size(), 28u);
  const uint32 json_len = U32(raw, 12);
  g.json_text = raw.substr(20, json_len);
  const size_t bin_at = 20 + json_len;
  const uint32 bin_len = U32(raw, bin_at);
  g.bin = raw.substr(bin_at + 8, bin_len);
  g.j = json::parse(g.json_text);
  return g;
}

double Component(const Glb &g, int type, size_t at) {
  if (type == 5126) {
    float f;
    uint32 u = U32(g.bin, at);
    std::memcpy(&f, &u, 4);
    return f;
  }
  if (type == 5123)
    return static_cast<unsigned char>(g.bin[at]) |
           (static_cast<unsigned char>(g.bin[at + 1]) << 8);
  if (type == 5125) return U32(g.bin, at);
  ADD_FAILURE() << "component type " << type;
  return 0;
}

// The values of accessor `a` as doubles (floats and unsigned indices),
// dense, sparse over zeros, or zeros alone (no bufferView).
std::vector<double> Read(const Glb &g, int a) {
  const json &acc = g.j["accessors"][a];
  const int type = acc["componentType"].get<int>();
  const std::string t = acc["type"].get<std::string>();
  const size_t comps = t == "VEC3" ? 3 : t == "SCALAR" ? 1 : 0;
  EXPECT_GT(comps, 0u) << t;
  const size_t n = acc["count"].get<size_t>() * comps;
  const size_t size = type == 5123 ? 2 : 4;
  std::vector<double> out(n, 0.0);
  if (acc.contains("bufferView")) {
    const json &view = g.j["bufferViews"][acc["bufferView"].get<int>()];
    const size_t start = view["byteOffset"].get<size_t>() + acc.value("byteOffset", 0);
    EXPECT_LE(n * size, view["byteLength"].get<size_t>());
    EXPECT_LE(start + n * size, g.bin.size());
    for (size_t i = 0; i < n; ++i) out[i] = Component(g, type, start + i * size);
  }
  if (acc.contains("sparse")) {
    const json &sp = acc["sparse"];
    const size_t k = sp["count"].get<size_t>();
    const json &iv = g.j["bufferViews"][sp["indices"]["bufferView"].get<int>()];
    const json &vv = g.j["bufferViews"][sp["values"]["bufferView"].get<int>()];
    EXPECT_FALSE(iv.contains("target"));
    EXPECT_FALSE(vv.contains("target"));
    const int itype = sp["indices"]["componentType"].get<int>();
    const size_t isize = itype == 5123 ? 2 : 4;
    EXPECT_EQ(iv["byteLength"].get<size_t>(), k * isize);
    EXPECT_EQ(vv["byteLength"].get<size_t>(), k * comps * size);
    double last = -1;
    for (size_t i = 0; i < k; ++i) {
      const double v = Component(g, itype, iv["byteOffset"].get<size_t>() + i * isize);
      EXPECT_GT(v, last) << "sparse indices must increase";
      last = v;
      for (size_t c = 0; c < comps; ++c)
        out[static_cast<size_t>(v) * comps + c] =
            Component(g, type, vv["byteOffset"].get<size_t>() + (i * comps + c) * size);
    }
  }
  return out;
}

// The spec requires POSITION bounds; the validator demands that they equal
// the data's extremes exactly (as float32).
void ExpectBoundsEqualData(const Glb &g, int a) {
  const json &acc = g.j["accessors"][a];
  ASSERT_TRUE(acc.contains("min") && acc.contains("max")) << "accessor " << a;
  std::vector<double> d = Read(g, a);
  for (int c = 0; c < 3; ++c) {
    double mn = d[c], mx = d[c];
    for (size_t i = c; i < d.size(); i += 3) {
      mn = std::min(mn, d[i]);
      mx = std::max(mx, d[i]);
    }
    EXPECT_EQ(acc["min"][c].get<double>(), mn) << "accessor " << a << " axis " << c;
    EXPECT_EQ(acc["max"][c].get<double>(), mx) << "accessor " << a << " axis " << c;
  }
}

GltfAnimation Anim(const MatrixF &bsc, const BscNames &names,
                   const BlendshapeModel &m, double duration = 0,
                   double start = 0) {
  GltfAnimation a;
  MakeGltfAnimation(bsc, names, MapBscNamesToModel(names, m, "quad.mdl"),
                    m.NumShapes(), 60.0, start, duration, &a);
  return a;
}

std::string ErrorOf(const std::function<void()> &f) {
  try {
    f();
  } catch (const Error &e) {
    return e.what();
  }
  return "";
}

TEST(BscGltf, ContainerIsByteExact) {
  BlendshapeModel m = QuadModel();
  GltfFaceWriter w(m, GltfExportOptions());
  MatrixF bsc = MatrixF::Constant(3, 3, 0.25f);
  std::string raw = w.MakeGlb("utt1", Anim(bsc, BscNames(), m));
  ASSERT_GE(raw.size(), 28u);
  EXPECT_EQ(raw.substr(0, 4), "glTF");
  EXPECT_EQ(U32(raw, 4), 2u);
  EXPECT_EQ(U32(raw, 8), raw.size());
  const uint32 json_len = U32(raw, 12);
  EXPECT_EQ(json_len % 4, 0u);
  EXPECT_EQ(raw.substr(16, 4), "JSON");
  const size_t bin_at = 20 + json_len;
  ASSERT_LE(bin_at + 8, raw.size());
  const uint32 bin_len = U32(raw, bin_at);
  EXPECT_EQ(bin_len % 4, 0u);
  EXPECT_EQ(raw.substr(bin_at + 4, 4), std::string("BIN\0", 4));
  EXPECT_EQ(bin_at + 8 + bin_len, raw.size());
  // JSON padding is spaces after the closing brace.
  std::string js = raw.substr(20, json_len);
  size_t close = js.find_last_of('}');
  ASSERT_NE(close, std::string::npos);
  EXPECT_LT(js.size() - close, 5u);
  for (size_t i = close + 1; i < js.size(); ++i) EXPECT_EQ(js[i], ' ');

  Glb g = Split(raw);
  EXPECT_EQ(g.j["asset"]["version"], "2.0");
  ASSERT_EQ(g.j["buffers"].size(), 1u);
  EXPECT_EQ(g.j["buffers"][0]["byteLength"].get<size_t>(), g.bin.size());
  EXPECT_FALSE(g.j["buffers"][0].contains("uri"));
  for (const json &v : g.j["bufferViews"]) {
    EXPECT_EQ(v["byteOffset"].get<size_t>() % 4, 0u);
    EXPECT_LE(v["byteOffset"].get<size_t>() + v["byteLength"].get<size_t>(),
              g.bin.size());
  }
  // Padding after a 16-bit index view (2 triangles = 12 bytes: none here)
  // and everywhere else is zeros: the bytes between views are 0.
  std::vector<bool> used(g.bin.size(), false);
  for (const json &v : g.j["bufferViews"])
    for (size_t i = 0; i < v["byteLength"].get<size_t>(); ++i)
      used[v["byteOffset"].get<size_t>() + i] = true;
  for (size_t i = 0; i < used.size(); ++i)
    if (!used[i]) {
      EXPECT_EQ(g.bin[i], '\0') << "byte " << i;
    }

  std::string json_text, bin;
  ParseGlb(raw, "utt1.glb", &json_text, &bin);
  EXPECT_EQ(json_text, js);
  EXPECT_EQ(bin, g.bin);
}

TEST(BscGltf, MeshAndMorphTargetsMatchTheModelInMetres) {
  BlendshapeModel m = QuadModel();
  GltfFaceWriter w(m, GltfExportOptions());
  Glb g = Split(w.MakeGlb("utt1", Anim(MatrixF::Zero(2, 3), BscNames(), m)));
  ASSERT_EQ(g.j["meshes"].size(), 1u);
  const json &mesh = g.j["meshes"][0];
  const json &prim = mesh["primitives"][0];
  EXPECT_EQ(prim["mode"], 4);
  const int pos = prim["attributes"]["POSITION"];
  std::vector<double> p = Read(g, pos);
  ASSERT_EQ(p.size(), 15u);
  for (int i = 0; i < 5; ++i)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(p[3 * i + c], m.Neutral()(i, c) * 0.001, 1e-8);
  ExpectBoundsEqualData(g, pos);
  const json &acc = g.j["accessors"][pos];
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(acc["min"][c].get<double>(), 0.0);
    EXPECT_NEAR(acc["max"][c].get<double>(), 0.02, 1e-8);
  }
  std::vector<double> idx = Read(g, prim["indices"]);
  EXPECT_EQ(g.j["accessors"][prim["indices"].get<int>()]["componentType"], 5123);
  EXPECT_EQ(idx, (std::vector<double>{0, 1, 3, 0, 3, 2}));
  std::vector<double> nrm = Read(g, prim["attributes"]["NORMAL"]);
  ASSERT_EQ(nrm.size(), 15u);
  for (int i = 0; i < 5; ++i) {  // the flat quad and the fallback: +z
    EXPECT_NEAR(nrm[3 * i + 0], 0, 1e-7);
    EXPECT_NEAR(nrm[3 * i + 1], 0, 1e-7);
    EXPECT_NEAR(nrm[3 * i + 2], 1, 1e-7);
  }
  // The model's sRGB grey 0.5 is linear 0.214 in COLOR_0.
  std::vector<double> col = Read(g, prim["attributes"]["COLOR_0"]);
  ASSERT_EQ(col.size(), 15u);
  for (double c : col) EXPECT_NEAR(c, 0.2140411, 1e-6);

  ASSERT_EQ(prim["targets"].size(), 3u);
  EXPECT_EQ(mesh["extras"]["targetNames"],
            json({"jawOpen", "mouthClose", "eyeBlinkLeft"}));
  EXPECT_EQ(mesh["weights"], json({0.0, 0.0, 0.0}));
  for (int k = 0; k < 3; ++k) {
    const int a = prim["targets"][k]["POSITION"];
    std::vector<double> d = Read(g, a);
    for (int i = 0; i < 5; ++i)
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(d[3 * i + c], m.Deltas()(3 * i + c, k) * 0.001, 1e-8);
    ExpectBoundsEqualData(g, a);
  }
  const json &jaw = g.j["accessors"][prim["targets"][0]["POSITION"].get<int>()];
  EXPECT_NEAR(jaw["max"][2].get<double>(), 0.005, 1e-8);
  EXPECT_EQ(jaw["min"][2].get<double>(), 0.0);
  const json &close = g.j["accessors"][prim["targets"][1]["POSITION"].get<int>()];
  EXPECT_NEAR(close["min"][0].get<double>(), -0.002, 1e-8);

  // jawOpen lifts vertex 3: triangle (0,1,3) turns to (0,-50,100), triangle
  // (0,3,2) to (-50,0,100) (cross products, area-weighted).  Vertex 1 sees
  // the first only, vertices 0 and 3 both; vertex 4 keeps its fallback.
  std::vector<double> dn = Read(g, prim["targets"][0]["NORMAL"]);
  const double r5 = std::sqrt(5.0), r18 = std::sqrt(18.0);
  EXPECT_NEAR(dn[3 * 1 + 1], -1 / r5, 1e-6);
  EXPECT_NEAR(dn[3 * 1 + 2], 2 / r5 - 1, 1e-6);
  EXPECT_NEAR(dn[3 * 2 + 0], -1 / r5, 1e-6);
  EXPECT_NEAR(dn[3 * 0 + 0], -1 / r18, 1e-6);
  EXPECT_NEAR(dn[3 * 0 + 1], -1 / r18, 1e-6);
  EXPECT_NEAR(dn[3 * 3 + 2], 4 / r18 - 1, 1e-6);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(dn[3 * 4 + c], 0.0);
  // A shape that moves vertex 0 within the plane leaves every normal.
  for (double v : Read(g, prim["targets"][1]["NORMAL"])) EXPECT_NEAR(v, 0, 1e-7);
}

TEST(BscGltf, AnimationWeightsRoundTripThroughNames) {
  BlendshapeModel m = QuadModel();
  GltfFaceWriter w(m, GltfExportOptions());
  // The archive has two of the three shapes, in another order.
  BscNames names({"mouthClose", "jawOpen"}, "names.txt");
  MatrixF bsc(4, 2);
  bsc << 0.1f, 0.9f, 0.2f, 0.8f, 0.3f, 0.7f, 0.4f, 0.6f;
  // 4 frames span 0.05 s; the audio lasts 0.1 s: one more key at its end.
  GltfAnimation anim = Anim(bsc, names, m, 0.1, 0.5);
  ASSERT_EQ(anim.times.size(), 5u);
  Glb g = Split(w.MakeGlb("utt1", anim));
  ASSERT_EQ(g.j["animations"].size(), 1u);
  const json &an = g.j["animations"][0];
  EXPECT_EQ(an["name"], "utt1");
  ASSERT_EQ(an["channels"].size(), 1u);
  EXPECT_EQ(an["channels"][0]["target"]["path"], "weights");
  const int node = an["channels"][0]["target"]["node"];
  EXPECT_EQ(g.j["nodes"][node]["mesh"], 0);
  const json &s = an["samplers"][an["channels"][0]["sampler"].get<int>()];
  EXPECT_EQ(s["interpolation"], "LINEAR");
  std::vector<double> t = Read(g, s["input"]);
  ASSERT_EQ(t.size(), 5u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(t[k], static_cast<float>(0.5 + k / 60.0));
  EXPECT_EQ(t[4], static_cast<float>(0.6));
  const json &in = g.j["accessors"][s["input"].get<int>()];
  EXPECT_EQ(in["min"][0].get<double>(), t[0]);
  EXPECT_EQ(in["max"][0].get<double>(), t[4]);
  const json &out = g.j["accessors"][s["output"].get<int>()];
  EXPECT_EQ(out["count"].get<int>(), 5 * 3);  // keys x targets
  std::vector<double> wts = Read(g, s["output"]);
  ASSERT_EQ(wts.size(), 15u);
  for (int k = 0; k < 5; ++k) {
    const int f = std::min(k, 3);  // the end key holds the last frame
    EXPECT_EQ(wts[3 * k + 0], bsc(f, 1)) << "jawOpen key " << k;
    EXPECT_EQ(wts[3 * k + 1], bsc(f, 0)) << "mouthClose key " << k;
    EXPECT_EQ(wts[3 * k + 2], 0.0) << "eyeBlinkLeft key " << k;
  }
}

TEST(BscGltf, ClipLastsNFramesOrTheAudio) {
  BlendshapeModel m = QuadModel();
  MatrixF bsc = MatrixF::Zero(7, 3);  // frames at 0 .. 0.1 s
  // Without the audio's duration the clip lasts N / rate = 7 / 60 s, as the
  // JSON export says: a last key there holds the last frame.
  GltfAnimation a = Anim(bsc, BscNames(), m);
  ASSERT_EQ(a.times.size(), 8u);
  EXPECT_FLOAT_EQ(a.times.back(), 7.0f / 60.0f);
  EXPECT_EQ(Anim(bsc, BscNames(), m, 0.1).times.size(), 7u);
  EXPECT_EQ(Anim(bsc, BscNames(), m, 0.09).times.size(), 7u);  // within a frame
  EXPECT_EQ(Anim(bsc, BscNames(), m, 0.2).times.size(), 8u);
  std::string e = ErrorOf([&] { Anim(bsc, BscNames(), m, 0.05); });
  EXPECT_NE(e.find("7 frames at 60 fps run to 0.1 s, more than one frame past "
                   "the audio's duration 0.05 s"),
            std::string::npos)
      << e;
}

TEST(BscGltf, BadInputErrorsSayWhatIsWrong) {
  BlendshapeModel m = QuadModel();
  std::string e = ErrorOf([&] {
    MapBscNamesToModel(BscNames({"jawOpen", "tongueOut", "cheekPuff"}, "n.txt"), m,
                       "quad.mdl");
  });
  EXPECT_NE(e.find("unknown blendshape names in n.txt (3 names), not shapes of "
                   "model quad.mdl (3 shapes): tongueOut, cheekPuff"),
            std::string::npos)
      << e;

  BscNames names({"jawOpen", "mouthClose"}, "n.txt");
  e = ErrorOf([&] { Anim(MatrixF::Zero(3, 3), names, m); });
  EXPECT_NE(e.find("3 columns, but n.txt has 2 names"), std::string::npos) << e;
  e = ErrorOf([&] { Anim(MatrixF::Zero(3, 2), BscNames(), m); });
  EXPECT_NE(e.find("2 columns, but the model has 3 shapes"), std::string::npos) << e;
  MatrixF nan = MatrixF::Zero(4, 2);
  nan(2, 1) = std::nanf("");
  e = ErrorOf([&] { Anim(nan, names, m); });
  EXPECT_NE(e.find("at frame 2, column 1 (mouthClose)"), std::string::npos) << e;
  e = ErrorOf([&] { Anim(MatrixF(0, 2), names, m); });
  EXPECT_NE(e.find("no frames"), std::string::npos) << e;

  BlendshapeModel none;
  MatrixF v = m.Neutral();
  none.SetMesh(v, m.Triangles());
  e = ErrorOf([&] { GltfFaceWriter w(none, GltfExportOptions()); });
  EXPECT_NE(e.find("no blendshapes"), std::string::npos) << e;
}

TEST(BscGltf, NamesThatAreNotUtf8AreReplacedNotFatal) {
  BlendshapeModel m = QuadModel();
  Glb g = Split(GltfFaceWriter(m, GltfExportOptions())
                    .MakeGlb("utt\xff\"1", Anim(MatrixF::Zero(1, 3), BscNames(), m)));
  EXPECT_EQ(g.j["animations"][0]["name"], "utt\xef\xbf\xbd\"1");
}

TEST(BscGltf, SparseTargetsHoldTheSameDeltas) {
  BlendshapeModel m = QuadModel();
  GltfExportOptions sparse_opts;
  sparse_opts.sparse_targets = true;
  GltfAnimation anim = Anim(MatrixF::Zero(2, 3), BscNames(), m);
  Glb dense = Split(GltfFaceWriter(m, GltfExportOptions()).MakeGlb("u", anim));
  Glb sparse = Split(GltfFaceWriter(m, sparse_opts).MakeGlb("u", anim));
  EXPECT_LT(sparse.raw.size(), dense.raw.size());
  const json &pd = dense.j["meshes"][0]["primitives"][0];
  const json &ps = sparse.j["meshes"][0]["primitives"][0];
  // jawOpen moves one vertex, mouthClose one, eyeBlinkLeft none; jawOpen's
  // normals change at all four quad vertices, mouthClose's at none.
  const int moved_pos[3] = {1, 1, 0}, moved_nrm[3] = {4, 0, 0};
  for (int k = 0; k < 3; ++k) {
    for (const char *attr : {"POSITION", "NORMAL"}) {
      const int a = ps["targets"][k][attr];
      const json &acc = sparse.j["accessors"][a];
      EXPECT_FALSE(acc.contains("bufferView"));
      const int moved = std::string(attr) == "POSITION" ? moved_pos[k] : moved_nrm[k];
      if (moved == 0) {
        EXPECT_FALSE(acc.contains("sparse")) << attr << " " << k;
      } else {
        ASSERT_TRUE(acc.contains("sparse")) << attr << " " << k;
        EXPECT_EQ(acc["sparse"]["count"], moved) << attr << " " << k;
      }
      EXPECT_EQ(Read(sparse, a), Read(dense, pd["targets"][k][attr])) << attr << " " << k;
    }
    ExpectBoundsEqualData(sparse, ps["targets"][k]["POSITION"]);
  }
  for (const json &v : sparse.j["bufferViews"]) EXPECT_EQ(v["byteOffset"].get<size_t>() % 4, 0u);
}

TEST(BscGltf, WithoutNormalsOrColours) {
  BlendshapeModel m = QuadModel(false);
  GltfExportOptions opts;
  opts.normals = false;
  GltfFaceWriter w(m, opts);
  Glb g = Split(w.MakeGlb("u", Anim(MatrixF::Zero(1, 3), BscNames(), m)));
  const json &prim = g.j["meshes"][0]["primitives"][0];
  EXPECT_FALSE(prim["attributes"].contains("NORMAL"));
  EXPECT_FALSE(prim["attributes"].contains("COLOR_0"));
  EXPECT_FALSE(prim["targets"][0].contains("NORMAL"));
  // The sRGB skin tone 0.8 as a linear factor.
  EXPECT_NEAR(g.j["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"][0].get<double>(),
              0.6038273, 1e-6);
}

TEST(BscGltf, LargeMeshesUse32BitIndicesAndOddIndexCountsArePadded) {
  BlendshapeModel m;
  const int nv = 70000;
  MatrixF v = MatrixF::Zero(nv, 3);
  v(1, 0) = 1;
  v(nv - 1, 1) = 1;
  m.SetMesh(v, {{0, 1, nv - 1}});
  m.SetShapes(MatrixF::Zero(3 * nv, 1), {"jawOpen"});
  GltfExportOptions opts;
  opts.normals = false;
  Glb g = Split(GltfFaceWriter(m, opts).MakeGlb("u", Anim(MatrixF::Zero(1, 1), BscNames(), m)));
  const json &prim = g.j["meshes"][0]["primitives"][0];
  EXPECT_EQ(g.j["accessors"][prim["indices"].get<int>()]["componentType"], 5125);
  EXPECT_EQ(Read(g, prim["indices"]), (std::vector<double>{0, 1, nv - 1.0}));

  // One triangle with 16-bit indices is 6 bytes: the next view starts at 8.
  BlendshapeModel small = QuadModel();
  small.SetMesh(small.Neutral(), {{0, 1, 3}});
  Glb s = Split(GltfFaceWriter(small, GltfExportOptions())
                    .MakeGlb("u", Anim(MatrixF::Zero(1, 3), BscNames(), small)));
  const json &p2 = s.j["meshes"][0]["primitives"][0];
  const json &iv = s.j["bufferViews"][s.j["accessors"][p2["indices"].get<int>()]["bufferView"].get<int>()];
  EXPECT_EQ(iv["byteLength"], 6);
  EXPECT_EQ(Read(s, p2["indices"]), (std::vector<double>{0, 1, 3}));
  for (const json &v2 : s.j["bufferViews"]) EXPECT_EQ(v2["byteOffset"].get<size_t>() % 4, 0u);
}

TEST(ParseGlb, RejectsBrokenContainers) {
  BlendshapeModel m = QuadModel();
  std::string raw = GltfFaceWriter(m, GltfExportOptions())
                        .MakeGlb("u", Anim(MatrixF::Zero(1, 3), BscNames(), m));
  std::string j, b;
  EXPECT_NE(ErrorOf([&] { ParseGlb(raw.substr(0, raw.size() - 4), "x.glb", &j, &b); })
                .find("header says"),
            std::string::npos);
  std::string bad = raw;
  bad[0] = 'G';
  EXPECT_NE(ErrorOf([&] { ParseGlb(bad, "x.glb", &j, &b); }).find("x.glb: no glTF magic"),
            std::string::npos);
  bad = raw;
  bad[4] = 1;
  EXPECT_NE(ErrorOf([&] { ParseGlb(bad, "x.glb", &j, &b); }).find("version 1"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseGlb("glTF", "x.glb", &j, &b); }).find("too short"),
            std::string::npos);
}

}  // namespace
}  // namespace lipkit

namespace lipkit {
namespace {

// IEC 61966-2-1's decoding at known points (within 1e-6): the linear toe,
// the knee, mid grey, the ends, and clamping.
TEST(SrgbToLinear, MatchesTheStandardsCurve) {
  EXPECT_NEAR(SrgbToLinear(0.0f), 0.0, 1e-7);
  EXPECT_NEAR(SrgbToLinear(0.04f), 0.04 / 12.92, 1e-7);
  EXPECT_NEAR(SrgbToLinear(0.5f), 0.2140411, 1e-6);
  EXPECT_NEAR(SrgbToLinear(0.8f), 0.6038273, 1e-6);
  EXPECT_NEAR(SrgbToLinear(1.0f), 1.0, 1e-6);
  EXPECT_NEAR(SrgbToLinear(1.5f), 1.0, 1e-6);
  EXPECT_NEAR(SrgbToLinear(-0.1f), 0.0, 1e-7);
}

}  // namespace
}  // namespace lipkit
