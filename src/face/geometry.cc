// face/geometry.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/geometry.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "base/log.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

namespace {
Mat3 Skew(const Vec3 &w) {
  Mat3 s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return s;
}
}  // namespace

Mat3 RotationFromVector(const Vec3 &rvec) {
  double theta = rvec.norm();
  Mat3 k = Skew(rvec);
  if (theta < 1e-8) return Mat3::Identity() + k + 0.5 * k * k;
  double a = std::sin(theta) / theta;
  double b = (1.0 - std::cos(theta)) / (theta * theta);
  return Mat3::Identity() + a * k + b * k * k;
}

Vec3 VectorFromRotation(const Mat3 &r) {
  Vec3 axis(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  // atan2 keeps the angle accurate near 0 and pi, where acos is not.
  double theta = std::atan2(0.5 * axis.norm(), 0.5 * (r.trace() - 1.0));
  if (theta < 1e-6) return 0.5 * axis;
  if (M_PI - theta < 1e-4) {
    // Near pi the antisymmetric part vanishes; take the axis from the
    // symmetric part, (R + R^T)/2 - cos(theta) I = (1 - cos(theta)) a a^T.
    double c = std::cos(theta);
    Mat3 s = 0.5 * (r + r.transpose()) - c * Mat3::Identity();
    int k = 0;
    for (int i = 1; i < 3; ++i)
      if (s(i, i) > s(k, k)) k = i;
    Vec3 a = s.col(k).normalized();
    if (a.dot(axis) < 0) a = -a;
    return theta * a;
  }
  return theta / (2.0 * std::sin(theta)) * axis;
}

double RotationAngleBetween(const Mat3 &a, const Mat3 &b) {
  return VectorFromRotation(a.transpose() * b).norm();
}

void RigidTransform::ComposeLeft(const Vec3 &w, const Vec3 &dt) {
  Mat3 dr = RotationFromVector(w);
  rotation = dr * rotation;
  translation = dr * translation + dt;
  // Re-orthonormalise so that long tracks do not drift off SO(3).
  Eigen::JacobiSVD<Mat3> svd(rotation, Eigen::ComputeFullU | Eigen::ComputeFullV);
  rotation = svd.matrixU() * svd.matrixV().transpose();
}

std::array<double, 6> RigidTransform::ToVector() const {
  Vec3 r = VectorFromRotation(rotation);
  return {r.x(), r.y(), r.z(), translation.x(), translation.y(),
          translation.z()};
}

RigidTransform RigidTransform::FromVector(const double *v6) {
  RigidTransform t;
  t.rotation = RotationFromVector(Vec3(v6[0], v6[1], v6[2]));
  t.translation = Vec3(v6[3], v6[4], v6[5]);
  return t;
}

void Camera::ProjectJacobian(const Vec3 &p, double j[2][3]) const {
  double iz = -1.0 / p.z();
  // u = cx + fx x iz, v = cy - fy y iz, d(iz)/dz = iz^2.
  j[0][0] = fx * iz;
  j[0][1] = 0;
  j[0][2] = fx * p.x() * iz * iz;
  j[1][0] = 0;
  j[1][1] = -fy * iz;
  j[1][2] = -fy * p.y() * iz * iz;
}

void Camera::Check() const {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    LK_ERR << "camera: bad image size " << width << " x " << height;
  if (!(fx > 0) || !(fy > 0)) LK_ERR << "camera: focal lengths must be > 0";
  if (!(depth_scale > 0)) LK_ERR << "camera: depth_scale must be > 0";
  if (!std::isfinite(cx) || !std::isfinite(cy))
    LK_ERR << "camera: principal point must be finite";
}

bool Camera::operator==(const Camera &o) const {
  return width == o.width && height == o.height && fx == o.fx &&
         fy == o.fy && cx == o.cx && cy == o.cy && depth_scale == o.depth_scale;
}

void ReadCameraFile(const std::string &rxfilename, Camera *cam) {
  std::istringstream is(ReadWholeFile(rxfilename));
  std::map<std::string, double> vals;
  std::string line;
  int32 lineno = 0;
  while (std::getline(is, line)) {
    ++lineno;
    std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::vector<std::string> f;
    SplitStringToVector(line, " \t\r", true, &f);
    if (f.empty()) continue;
    double v;
    if (f.size() != 2 || !ConvertStringToReal(f[1], &v))
      LK_ERR << "camera file " << PrintableRxfilename(rxfilename) << " line "
             << lineno << ": expected \"name value\", got \"" << line << "\"";
    vals[f[0]] = v;
  }
  const char *names[] = {"width", "height", "fx", "fy", "cx", "cy",
                         "depth_scale"};
  for (const char *n : names)
    if (!vals.count(n))
      LK_ERR << "camera file " << PrintableRxfilename(rxfilename)
             << ": missing field \"" << n << "\"";
  for (const auto &kv : vals)
    if (std::find(std::begin(names), std::end(names), kv.first) ==
        std::end(names))
      LK_ERR << "camera file " << PrintableRxfilename(rxfilename)
             << ": unknown field \"" << kv.first << "\"";
  cam->width = static_cast<int32>(vals["width"]);
  cam->height = static_cast<int32>(vals["height"]);
  cam->fx = vals["fx"];
  cam->fy = vals["fy"];
  cam->cx = vals["cx"];
  cam->cy = vals["cy"];
  cam->depth_scale = vals["depth_scale"];
  try {
    cam->Check();
  } catch (const Error &e) {
    LK_ERR << "camera file " << PrintableRxfilename(rxfilename) << ": "
           << e.message();
  }
}

void WriteCameraFile(const std::string &wxfilename, const Camera &cam) {
  std::ostringstream os;
  os.precision(10);
  os << "# pinhole intrinsics (pixels); depth_scale = mm per depth-PNG unit\n"
     << "width " << cam.width << "\nheight " << cam.height << "\nfx " << cam.fx
     << "\nfy " << cam.fy << "\ncx " << cam.cx << "\ncy " << cam.cy
     << "\ndepth_scale " << cam.depth_scale << "\n";
  Output out(wxfilename, false, false);
  out.Stream() << os.str();
  if (!out.Close()) LK_ERR << "could not write " << wxfilename;
}

void ComputeVertexNormals(const MatrixF &verts,
                          const std::vector<Triangle> &tris,
                          MatrixF *normals) {
  normals->setZero(verts.rows(), 3);
  for (const Triangle &t : tris) {
    const float *a = &verts(t[0], 0), *b = &verts(t[1], 0), *c = &verts(t[2], 0);
    float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    float e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    // The cross product's length is twice the area: area weighting for free.
    float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                  e1[0] * e2[1] - e1[1] * e2[0]};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) (*normals)(t[k], d) += n[d];
  }
  for (int i = 0; i < normals->rows(); ++i) {
    float len = normals->row(i).norm();
    if (len > 0) normals->row(i) /= len;
  }
}

}  // namespace lipkit
