// face/generic-model.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/generic-model.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <sstream>

#include "base/log.h"

namespace lipkit {

void GenericModelOptions::Register(OptionsItf *opts) {
  opts->Register("grid-spacing", &grid_spacing,
                 "Spacing of the face-surface vertices, mm");
}
void GenericModelOptions::Validate() const {
  if (!(grid_spacing >= 1.0f && grid_spacing <= 10.0f))
    LK_ERR << "--grid-spacing must be in [1, 10] mm, got " << grid_spacing;
}
std::string GenericModelOptions::ToString() const {
  std::ostringstream os;
  os << "grid-spacing=" << grid_spacing;
  return os.str();
}

void SubjectOptions::Register(OptionsItf *opts) {
  opts->Register("shape-stddev", &shape_stddev,
                 "Std-dev of the smooth identity offsets of the neutral, mm");
  opts->Register("scale-stddev", &scale_stddev,
                 "Std-dev of the per-axis head scale (relative)");
  opts->Register("delta-stddev", &delta_stddev,
                 "Std-dev of the smooth gain applied to each delta (relative)");
  opts->Register("delta-offset-stddev", &delta_offset_stddev,
                 "Std-dev of smooth offsets added to each delta, mm");
}
void SubjectOptions::Validate() const {
  if (shape_stddev < 0 || scale_stddev < 0 || scale_stddev > 0.3f ||
      delta_stddev < 0 || delta_stddev > 1.0f || delta_offset_stddev < 0)
    LK_ERR << "subject options out of range: " << ToString();
}
std::string SubjectOptions::ToString() const {
  std::ostringstream os;
  os << "shape-stddev=" << shape_stddev << " scale-stddev=" << scale_stddev
     << " delta-stddev=" << delta_stddev
     << " delta-offset-stddev=" << delta_offset_stddev;
  return os.str();
}

namespace {

// Face layout, mm.  The face looks along +z; +x is the subject's left.
const double kMouthY = -42.0;      // the line where the lips meet
const double kMouthHalfW = 24.0;   // mouth corners at x = +-kMouthHalfW
const double kEyeX = 32.0, kEyeY = 30.0;  // eye centres (+-kEyeX, kEyeY)
const double kEyeRx = 13.0, kEyeRy = 6.0; // eye opening semi-axes
const double kDomainRx = 78.0, kDomainRy = 112.0, kDomainCy = -10.0;
const Vec3 kJawHinge(0.0, 5.0, -20.0);
const double kJawAngle = 0.18;  // radians at jawOpen = 1

double Smooth(double t) {
  if (t <= 0) return 0;
  if (t >= 1) return 1;
  return t * t * (3 - 2 * t);
}
// 1 for d < a, falling smoothly to 0 at d = a + b.
double Plateau(double d, double a, double b) { return 1.0 - Smooth((d - a) / b); }
double Gauss(double dx, double dy, double sx, double sy) {
  return std::exp(-0.5 * (dx * dx / (sx * sx) + dy * dy / (sy * sy)));
}

enum VertexKind { kSurface = 0, kUpperLip = 1, kLowerLip = 2, kCavity = 3 };

struct Vert {
  double x, y, z;
  VertexKind kind;
};

double SurfaceDepth(double x, double y) {
  double ax = std::fabs(x);
  double e = 1.0 - (x / 86.0) * (x / 86.0) -
             ((y - kDomainCy) / 122.0) * ((y - kDomainCy) / 122.0);
  double z = 100.0 * std::sqrt(std::max(e, 0.0));
  // Nose: a ridge widening towards the tip, the tip, and the wings.
  double ridge_w = 5.0 + 0.12 * std::max(0.0, 35.0 - y);
  double ridge = 18.0 * Smooth((35.0 - y) / 45.0) *
                 std::exp(-0.5 * x * x / (ridge_w * ridge_w));
  if (y < -18.0) ridge *= std::exp(-0.5 * (y + 18.0) * (y + 18.0) / 16.0);
  z += ridge + 5.0 * Gauss(ax - 13.0, y + 20.0, 5.0, 5.0);
  // Eye sockets and eyeballs.
  z -= 9.0 * Gauss(ax - kEyeX, y - kEyeY, 16.0, 10.0);
  double ex = (ax - kEyeX) / kEyeRx, ey = (y - kEyeY) / kEyeRy;
  double r2 = ex * ex + ey * ey;
  if (r2 < 1.0) z += 4.0 * (1.0 - r2);
  z += 5.0 * Gauss(ax - 30.0, y - 45.0, 22.0, 6.0);  // brow ridge
  z += 5.0 * Gauss(ax - 45.0, y - 5.0, 14.0, 14.0);  // cheekbones
  z += 5.0 * Gauss(x, y - (kMouthY + 5.0), 20.0, 4.0);  // upper lip
  z += 6.0 * Gauss(x, y - (kMouthY - 6.0), 18.0, 5.0);  // lower lip
  z -= 2.0 * Gauss(x, y + 60.0, 18.0, 4.0);              // under the lip
  z += 7.0 * Gauss(x, y + 88.0, 22.0, 14.0);             // chin
  return z;
}

bool InDomain(double x, double y) {
  double a = x / kDomainRx, b = (y - kDomainCy) / kDomainRy;
  return a * a + b * b <= 1.0;
}

Eigen::Vector3f Albedo(const Vert &v) {
  Eigen::Vector3f skin(0.86f, 0.67f, 0.56f);
  if (v.kind == kCavity) {
    // Teeth along the top of the cavity, a dark mouth below them.
    if (v.y > kMouthY - 1.0) return Eigen::Vector3f(0.92f, 0.90f, 0.84f);
    return Eigen::Vector3f(0.16f, 0.05f, 0.05f);
  }
  double ax = std::fabs(v.x);
  double ex = (ax - kEyeX) / kEyeRx, ey = (v.y - kEyeY) / kEyeRy;
  double er = std::sqrt(ex * ex + ey * ey);
  double dist_c = std::hypot(ax - kEyeX, v.y - kEyeY);
  if (er < 1.0) {
    if (dist_c < 2.5) return Eigen::Vector3f(0.04f, 0.03f, 0.03f);
    if (dist_c < 5.5) return Eigen::Vector3f(0.30f, 0.18f, 0.10f);
    return Eigen::Vector3f(0.95f, 0.94f, 0.91f);
  }
  double bx = (ax - 32.0) / 20.0, by = (v.y - 44.0 - 0.08 * (ax - 20)) / 3.5;
  if (bx * bx + by * by < 1.0) return Eigen::Vector3f(0.33f, 0.23f, 0.18f);
  double lh = v.y >= kMouthY ? 8.0 : 10.0;
  double lx = v.x / (kMouthHalfW + 2.0), ly = (v.y - kMouthY) / lh;
  double lr = lx * lx + ly * ly;
  if (lr < 1.0) {
    float t = static_cast<float>(Smooth((1.0 - lr) / 0.3));
    Eigen::Vector3f lip(0.74f, 0.40f, 0.40f);
    return (1 - t) * skin + t * lip;
  }
  return skin;
}

// Region weights used by the deformation fields.
struct Regions {
  const Vert &v;
  double ax;
  explicit Regions(const Vert &vv) : v(vv), ax(std::fabs(vv.x)) {}
  bool Cavity() const { return v.kind == kCavity; }
  // Lips: 1 at the lip line inside the corners, 0 ~10 mm away.
  double UpperLip() const {
    if (Cavity() || v.kind == kLowerLip || (v.y < kMouthY)) return 0;
    return Plateau(ax, kMouthHalfW - 2, 9) * Plateau(v.y - kMouthY, 3, 10);
  }
  double LowerLip() const {
    if (Cavity() || v.kind == kUpperLip || (v.y > kMouthY)) return 0;
    return Plateau(ax, kMouthHalfW - 2, 9) * Plateau(kMouthY - v.y, 3, 12);
  }
  double Lips() const { return std::max(UpperLip(), LowerLip()); }
  // The area around the mouth that follows the lips sideways.
  double MouthArea() const {
    if (Cavity()) return Plateau(ax, 20, 10);
    return Gauss(v.x, v.y - kMouthY, 26.0, 16.0);
  }
  // The mandible: everything below a line from the mouth corners up to
  // the ears, with a smooth border so the cheeks stretch.
  double Jaw() const {
    // The floor of the mouth follows the jaw, the teeth stay.
    if (Cavity()) return Smooth((kMouthY - 2.0 - v.y) / 28.0);
    if (v.kind == kLowerLip) return 1.0;
    if (v.kind == kUpperLip) return 0.0;
    double bound = kMouthY + std::max(0.0, ax - kMouthHalfW) * 0.45;
    double w = Smooth((bound - v.y + 4.0) / 22.0);
    if (v.y < kMouthY) w = std::max(w, Plateau(ax, kMouthHalfW - 3, 6));
    return w;
  }
  double Side(int side) const {  // +1 subject's left (+x), -1 right
    return Smooth((side * v.x + 6.0) / 12.0);
  }
  // Corner of the mouth on one side.
  double Corner(int side, double s) const {
    if (Cavity()) return 0;
    return Gauss(v.x - side * kMouthHalfW, v.y - kMouthY, s, s);
  }
  double EyeR(int side) const {
    double ex = (v.x - side * kEyeX) / kEyeRx, ey = (v.y - kEyeY) / kEyeRy;
    return std::sqrt(ex * ex + ey * ey);
  }
  // Upper lid: the upper half of the opening plus the lid skin above it.
  double UpperLid(int side) const {
    if (Cavity() || v.y < kEyeY - 1.0) return 0;
    double ex = (v.x - side * kEyeX) / kEyeRx;
    if (std::fabs(ex) > 1.3) return 0;
    double r = EyeR(side);
    return Plateau(r, 1.0, 0.6) * Plateau(std::fabs(ex), 0.9, 0.4);
  }
  double LowerLid(int side) const {
    if (Cavity() || v.y > kEyeY + 1.0) return 0;
    double ex = (v.x - side * kEyeX) / kEyeRx;
    return Plateau(EyeR(side), 1.0, 0.7) * Plateau(std::fabs(ex), 0.9, 0.4);
  }
  // The eyeball inside the opening: 1 at the iris, 0 at the lids.
  double Iris(int side) const {
    if (Cavity()) return 0;
    double r = EyeR(side);
    return r < 1.0 ? (1 - r * r) * (1 - r * r) : 0.0;
  }
  double Brow(int side, double cx, double sx) const {
    if (Cavity()) return 0;
    return Gauss(v.x - side * cx, v.y - 46.0, sx, 9.0);
  }
};

Vec3 JawRotation(const Vert &v, double angle) {
  Vec3 p(v.x, v.y, v.z);
  Vec3 r = p - kJawHinge;
  double c = std::cos(angle), s = std::sin(angle);
  Vec3 q(r.x(), r.y() * c - r.z() * s, r.y() * s + r.z() * c);
  return q + kJawHinge - p;
}

typedef std::function<Vec3(const Vert &, const Regions &, const Vec3 &n)>
    Field;

std::map<std::string, Field> MakeFields() {
  std::map<std::string, Field> f;
  for (int side : {+1, -1}) {
    std::string s = side > 0 ? "Left" : "Right";
    f["eyeBlink" + s] = [side](const Vert &v, const Regions &r, const Vec3 &) {
      double close_y = kEyeY - 2.0;
      double wu = r.UpperLid(side), wl = r.LowerLid(side);
      double dy = wu * (close_y - v.y) * (v.y > close_y ? 1.0 : 0.0) +
                  wl * 0.25 * (close_y - v.y) * (v.y < close_y ? 1.0 : 0.0);
      return Vec3(0, dy, 2.0 * r.Iris(side));
    };
    // Gaze moves the iris within the opening; "In" is towards the nose.
    f["eyeLookDown" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      return Vec3(0, -3.5 * r.Iris(side), 0);
    };
    f["eyeLookUp" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      return Vec3(0, 3.5 * r.Iris(side), 0);
    };
    f["eyeLookIn" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      return Vec3(-side * 5.0 * r.Iris(side), 0, 0);
    };
    f["eyeLookOut" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      return Vec3(side * 5.0 * r.Iris(side), 0, 0);
    };
    f["eyeSquint" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      double w = r.LowerLid(side) +
                 0.6 * Gauss(r.v.x - side * kEyeX, r.v.y - (kEyeY - 12), 14, 7);
      return Vec3(0, 2.5 * w, 0.8 * w);
    };
    f["eyeWide" + s] = [side](const Vert &v, const Regions &r, const Vec3 &) {
      double w = r.UpperLid(side) * (v.y > kEyeY ? 1.0 : 0.0);
      return Vec3(0, 3.0 * w, 0.5 * w);
    };
    f["jaw" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      return Vec3(side * 9.0 * r.Jaw(), 0, 0);
    };
    f["mouth" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      double w = std::max(r.MouthArea(), r.Lips());
      return Vec3(side * 8.0 * w, 0, -0.5 * std::fabs(r.v.x) / 30.0 * w);
    };
    f["mouthSmile" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      double w = r.Corner(side, 13.0);
      return Vec3(side * 6.0 * w, 7.0 * w, -2.0 * w);
    };
    f["mouthFrown" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      double w = r.Corner(side, 12.0);
      return Vec3(side * 1.5 * w, -7.0 * w, -1.0 * w);
    };
    f["mouthDimple" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      double w = r.Corner(side, 11.0);
      return Vec3(side * 4.0 * w, 0.5 * w, -4.5 * w);
    };
    f["mouthStretch" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      double w = std::max(r.Corner(side, 15.0),
                          0.6 * r.LowerLip() * r.Side(side));
      return Vec3(side * 7.0 * w, -4.0 * w, -1.5 * w);
    };
    f["mouthPress" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      double u = r.UpperLip() * r.Side(side), l = r.LowerLip() * r.Side(side);
      return Vec3(0, -1.5 * u + 2.0 * l, -2.5 * (u + l));
    };
    f["mouthLowerDown" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      double w = r.LowerLip() * r.Side(side);
      return Vec3(0, -6.0 * w, -1.0 * w);
    };
    f["mouthUpperUp" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      double w = r.UpperLip() * r.Side(side);
      return Vec3(0, 5.5 * w, 1.0 * w);
    };
    f["browDown" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      double w = r.Brow(side, 28.0, 14.0);
      return Vec3(-side * 2.0 * w, -5.0 * w, -1.0 * w);
    };
    f["browOuterUp" + s] = [side](const Vert &, const Regions &r, const Vec3 &) {
      double w = r.Brow(side, 44.0, 10.0);
      return Vec3(0, 6.0 * w, 0);
    };
    f["cheekSquint" + s] = [side](const Vert &v, const Regions &r, const Vec3 &) {
      if (r.Cavity()) return Vec3(0, 0, 0);
      double w = Gauss(v.x - side * 40.0, v.y - 8.0, 13.0, 10.0);
      return Vec3(0, 4.0 * w, 1.5 * w);
    };
    f["noseSneer" + s] = [side](const Vert &v, const Regions &r, const Vec3 &) {
      if (r.Cavity()) return Vec3(0, 0, 0);
      double w = Gauss(v.x - side * 12.0, v.y + 10.0, 8.0, 11.0);
      return Vec3(side * 0.5 * w, 4.5 * w, 0.8 * w);
    };
  }
  f["browInnerUp"] = [](const Vert &, const Regions &r, const Vec3 &) {
    double w = r.Brow(+1, 14.0, 9.0) + r.Brow(-1, 14.0, 9.0);
    return Vec3(0, 6.0 * w, 0.5 * w);
  };
  f["jawOpen"] = [](const Vert &v, const Regions &r, const Vec3 &) {
    return Vec3(r.Jaw() * JawRotation(v, kJawAngle));
  };
  f["jawForward"] = [](const Vert &, const Regions &r, const Vec3 &) {
    return Vec3(0, 0, 7.0 * r.Jaw());
  };
  // mouthClose brings the lips together against an open jaw: the lower lip
  // moves back up most of the way jawOpen took it, the upper lip down.
  f["mouthClose"] = [](const Vert &v, const Regions &r, const Vec3 &) {
    Vec3 jaw = JawRotation(v, kJawAngle);
    return Vec3(-0.75 * r.LowerLip() * jaw + r.UpperLip() * Vec3(0, -0.25 * jaw.y(), 0));
  };
  f["mouthFunnel"] = [](const Vert &v, const Regions &r, const Vec3 &) {
    double w = r.Lips();
    double open = (v.kind == kUpperLip || v.y > kMouthY) ? 3.0 : -4.0;
    double centre = Plateau(std::fabs(v.x), 8, 14);
    return Vec3(-0.25 * v.x * w, open * w * centre, 7.0 * w);
  };
  f["mouthPucker"] = [](const Vert &v, const Regions &r, const Vec3 &) {
    double w = std::max(r.Lips(), 0.7 * r.MouthArea());
    return Vec3(-0.4 * v.x * w, -0.15 * (v.y - kMouthY) * w, 9.0 * w);
  };
  f["mouthRollLower"] = [](const Vert &, const Regions &r, const Vec3 &) {
    double w = r.LowerLip();
    return Vec3(0, 2.0 * w, -5.0 * w);
  };
  f["mouthRollUpper"] = [](const Vert &, const Regions &r, const Vec3 &) {
    double w = r.UpperLip();
    return Vec3(0, -2.0 * w, -5.0 * w);
  };
  f["mouthShrugLower"] = [](const Vert &v, const Regions &r, const Vec3 &) {
    if (r.Cavity()) return Vec3(0, 0, 0);
    double w = std::max(r.LowerLip(), Gauss(v.x, v.y + 70.0, 20.0, 18.0));
    return Vec3(0, 4.0 * w, 3.0 * w);
  };
  f["mouthShrugUpper"] = [](const Vert &, const Regions &r, const Vec3 &) {
    double w = r.UpperLip();
    return Vec3(0, 3.5 * w, 2.5 * w);
  };
  // The cheeks inflate along the surface normal.
  f["cheekPuff"] = [](const Vert &v, const Regions &r, const Vec3 &n) {
    if (r.Cavity()) return Vec3(0, 0, 0);
    double w = Gauss(std::fabs(v.x) - 45.0, v.y + 32.0, 15.0, 16.0);
    return Vec3(8.0 * w * n);
  };
  return f;
}

}  // namespace

std::vector<std::string> GenericModelShapeNames() {
  std::vector<std::string> out;
  for (const auto &kv : MakeFields()) out.push_back(kv.first);
  return out;
}

void MakeGenericModel(const std::vector<std::string> &names,
                      const GenericModelOptions &opts, BlendshapeModel *model) {
  opts.Validate();
  std::map<std::string, Field> fields = MakeFields();
  for (const std::string &n : names)
    if (!fields.count(n))
      LK_ERR << "the generic face model has no blendshape named \"" << n
             << "\" (it knows the 51 ARKit names without tongueOut)";
  const double h = opts.grid_spacing;
  // Rows are placed so that the lip line is exactly a row.
  int32 jmin = static_cast<int32>(std::floor((kDomainCy - kDomainRy - kMouthY) / h));
  int32 jmax = static_cast<int32>(std::ceil((kDomainCy + kDomainRy - kMouthY) / h));
  int32 imax = static_cast<int32>(std::ceil(kDomainRx / h));
  int32 nx = 2 * imax + 1, ny = jmax - jmin + 1;
  int32 jseam = -jmin;
  std::vector<Vert> verts;
  std::vector<int32> idx(nx * ny, -1), lower(nx, -1);
  auto gx = [&](int32 i) { return (i - imax) * h; };
  auto gy = [&](int32 j) { return kMouthY + (j + jmin) * h; };
  // A grid cell is kept when all four corners lie in the face domain.
  std::vector<char> cell((nx - 1) * (ny - 1), 0);
  for (int32 j = 0; j + 1 < ny; ++j)
    for (int32 i = 0; i + 1 < nx; ++i)
      cell[j * (nx - 1) + i] = InDomain(gx(i), gy(j)) && InDomain(gx(i + 1), gy(j)) &&
                               InDomain(gx(i), gy(j + 1)) &&
                               InDomain(gx(i + 1), gy(j + 1));
  auto vertex = [&](int32 i, int32 j, bool lower_copy) {
    bool seam = j == jseam && std::fabs(gx(i)) < kMouthHalfW - 0.25 * h;
    int32 &slot = (seam && lower_copy) ? lower[i] : idx[j * nx + i];
    if (slot < 0) {
      slot = static_cast<int32>(verts.size());
      VertexKind k = seam ? (lower_copy ? kLowerLip : kUpperLip) : kSurface;
      verts.push_back({gx(i), gy(j), SurfaceDepth(gx(i), gy(j)), k});
    }
    return slot;
  };
  std::vector<Triangle> tris;
  for (int32 j = 0; j + 1 < ny; ++j)
    for (int32 i = 0; i + 1 < nx; ++i) {
      if (!cell[j * (nx - 1) + i]) continue;
      // The cell just below the lip line takes the lower-lip copies.
      bool below = j + 1 == jseam;
      int32 a = vertex(i, j, false), b = vertex(i + 1, j, false);
      int32 c = vertex(i + 1, j + 1, below), d = vertex(i, j + 1, below);
      // Counter-clockwise seen from +z; alternate diagonals for symmetry.
      bool flip = (gx(i) < 0);
      if (flip) {
        tris.push_back({a, b, d});
        tris.push_back({b, c, d});
      } else {
        tris.push_back({a, b, c});
        tris.push_back({a, c, d});
      }
    }
  // The mouth cavity: a dark wall (with teeth on top) behind the lips.
  {
    double z = SurfaceDepth(0, kMouthY) - 24.0;
    int32 cx = static_cast<int32>(std::ceil(26.0 / h));
    int32 cy0 = static_cast<int32>(std::floor(-30.0 / h)), cy1 = static_cast<int32>(std::ceil(10.0 / h));
    int32 w = 2 * cx + 1;
    int32 base = static_cast<int32>(verts.size());
    for (int32 j = cy0; j <= cy1; ++j)
      for (int32 i = -cx; i <= cx; ++i)
        verts.push_back({i * h, kMouthY + j * h, z - 0.002 * (i * h) * (i * h), kCavity});
    for (int32 j = 0; j < cy1 - cy0; ++j)
      for (int32 i = 0; i + 1 < w; ++i) {
        int32 a = base + j * w + i, b = a + 1, c = a + w + 1, d = a + w;
        tris.push_back({a, b, c});
        tris.push_back({a, c, d});
      }
  }
  int32 nv = static_cast<int32>(verts.size());
  MatrixF neutral(nv, 3), colors(nv, 3);
  for (int32 i = 0; i < nv; ++i) {
    neutral.row(i) << verts[i].x, verts[i].y, verts[i].z;
    Eigen::Vector3f a = Albedo(verts[i]);
    for (int c = 0; c < 3; ++c) colors(i, c) = a(c);
  }
  MatrixF normals;
  ComputeVertexNormals(neutral, tris, &normals);
  MatrixF deltas(3 * nv, names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    const Field &fld = fields[names[k]];
    for (int32 i = 0; i < nv; ++i) {
      Regions r(verts[i]);
      Vec3 n(normals(i, 0), normals(i, 1), normals(i, 2));
      Vec3 d = fld(verts[i], r, n);
      for (int c = 0; c < 3; ++c) deltas(3 * i + c, k) = static_cast<float>(d(c));
    }
  }
  // Landmarks: the vertex nearest (in x, y) to each target, among vertices
  // of the given kind.
  auto nearest = [&](double x, double y, VertexKind kind) {
    int32 best = -1;
    double bd = 1e30;
    for (int32 i = 0; i < nv; ++i) {
      if (verts[i].kind != kind && !(kind == kSurface && verts[i].kind != kCavity))
        continue;
      double d = (verts[i].x - x) * (verts[i].x - x) + (verts[i].y - y) * (verts[i].y - y);
      if (d < bd) bd = d, best = i;
    }
    return best;
  };
  std::vector<int32> lms;
  for (int32 k = 0; k < 17; ++k) {  // jaw contour, ear to ear via the chin
    double a = M_PI * (0.05 + 0.9 * k / 16.0);
    double x = -0.93 * kDomainRx * std::cos(a) * 0.98;
    double y = kDomainCy - 0.93 * kDomainRy * std::sin(a) * 0.9;
    lms.push_back(nearest(x, y, kSurface));
  }
  for (int side : {-1, +1})
    for (int32 k = 0; k < 5; ++k)  // brows, inner to outer
      lms.push_back(nearest(side * (14.0 + 9.0 * k), 46.0 + 0.08 * (9.0 * k - 6), kSurface));
  for (int32 k = 0; k < 4; ++k) lms.push_back(nearest(0, 30.0 - 13.0 * k, kSurface));
  for (int32 k = -2; k <= 2; ++k) lms.push_back(nearest(6.0 * k, -24.0, kSurface));
  for (int side : {-1, +1}) {  // eyes: corners and lids
    double cx = side * kEyeX;
    lms.push_back(nearest(cx - kEyeRx, kEyeY, kSurface));
    lms.push_back(nearest(cx - 4.0, kEyeY + kEyeRy * 0.9, kSurface));
    lms.push_back(nearest(cx + 4.0, kEyeY + kEyeRy * 0.9, kSurface));
    lms.push_back(nearest(cx + kEyeRx, kEyeY, kSurface));
    lms.push_back(nearest(cx + 4.0, kEyeY - kEyeRy * 0.9, kSurface));
    lms.push_back(nearest(cx - 4.0, kEyeY - kEyeRy * 0.9, kSurface));
  }
  for (int32 k = 0; k < 12; ++k) {  // outer lip contour
    double a = 2.0 * M_PI * k / 12.0;
    double ry = std::sin(a) > 0 ? 8.0 : 10.0;
    lms.push_back(nearest((kMouthHalfW + 1.0) * std::cos(a), kMouthY + ry * std::sin(a), kSurface));
  }
  for (int32 k = -1; k <= 1; ++k) lms.push_back(nearest(9.0 * k, kMouthY, kUpperLip));
  for (int32 k = -1; k <= 1; ++k) lms.push_back(nearest(9.0 * k, kMouthY, kLowerLip));
  lms.push_back(nearest(-kMouthHalfW, kMouthY, kSurface));
  lms.push_back(nearest(kMouthHalfW, kMouthY, kSurface));
  lms.push_back(nearest(-kEyeX, kEyeY, kSurface));  // pupils
  lms.push_back(nearest(kEyeX, kEyeY, kSurface));
  for (int side : {-1, +1})  // iris contour: right, top, left, bottom
    for (int32 k = 0; k < 4; ++k) {
      double a = 0.5 * M_PI * k;
      lms.push_back(nearest(side * kEyeX + 4.5 * std::cos(a), kEyeY + 3.5 * std::sin(a), kSurface));
    }
  model->SetMesh(neutral, tris);
  model->SetShapes(deltas, names);
  model->SetLandmarks(lms);
  model->SetColors(colors);
  model->Check();
}

void MakeSyntheticSubject(const BlendshapeModel &generic, uint32 seed,
                          const SubjectOptions &opts, BlendshapeModel *subject) {
  opts.Validate();
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const MatrixF &b0 = generic.Neutral();
  int32 nv = generic.NumVertices(), ns = generic.NumShapes();
  Eigen::Vector3f lo = b0.colwise().minCoeff().transpose(),
                  hi = b0.colwise().maxCoeff().transpose();
  std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y());
  // A smooth random field: a sum of Gaussian bumps with random centres.
  // Fields are functions of the neutral (x, y) so that the lip copies move
  // together and the mouth stays closed at rest.
  auto random_field = [&](int32 bumps, double width, double amp, int32 dims,
                          MatrixF *out) {
    out->setZero(nv, dims);
    for (int32 b = 0; b < bumps; ++b) {
      double cx = ux(rng), cy = uy(rng);
      double w = width * (0.7 + 0.6 * std::uniform_real_distribution<double>(0, 1)(rng));
      std::vector<double> a(dims);
      for (double &v : a) v = amp * gauss(rng);
      for (int32 i = 0; i < nv; ++i) {
        double g = Gauss(b0(i, 0) - cx, b0(i, 1) - cy, w, w);
        for (int32 d = 0; d < dims; ++d) (*out)(i, d) += static_cast<float>(a[d] * g);
      }
    }
  };
  MatrixF neutral = b0, offs;
  double sx = 1 + opts.scale_stddev * gauss(rng), sy = 1 + opts.scale_stddev * gauss(rng),
         sz = 1 + opts.scale_stddev * gauss(rng);
  // Bumps of 25-40 mm: the size of a nose, a cheek, a chin.
  random_field(14, 30.0, opts.shape_stddev, 3, &offs);
  for (int32 i = 0; i < nv; ++i) {
    neutral(i, 0) = static_cast<float>(b0(i, 0) * sx);
    neutral(i, 1) = static_cast<float>(b0(i, 1) * sy);
    neutral(i, 2) = static_cast<float>(b0(i, 2) * sz);
    neutral.row(i) += offs.row(i);
  }
  MatrixF deltas = generic.Deltas(), gain, doff;
  for (int32 k = 0; k < ns; ++k) {
    random_field(4, 35.0, opts.delta_stddev, 1, &gain);
    random_field(4, 30.0, opts.delta_offset_stddev, 3, &doff);
    for (int32 i = 0; i < nv; ++i) {
      double g = 1.0 + gain(i, 0);
      float mag = 0;
      for (int c = 0; c < 3; ++c) mag = std::max(mag, std::fabs(generic.Deltas()(3 * i + c, k)));
      // Offsets only where the shape already moves the face, so a subject
      // never grows motion in regions a shape does not touch.
      double support = std::min(1.0, mag / 1.0);
      double scale[3] = {sx, sy, sz};
      for (int c = 0; c < 3; ++c)
        deltas(3 * i + c, k) = static_cast<float>(
            generic.Deltas()(3 * i + c, k) * g * scale[c] + support * doff(i, c));
    }
  }
  subject->SetMesh(neutral, generic.Triangles());
  subject->SetShapes(deltas, generic.Names());
  subject->SetLandmarks(generic.Landmarks());
  subject->SetColors(generic.Colors());
  subject->Check();
}

}  // namespace lipkit
