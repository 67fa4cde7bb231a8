// face/face-render.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/face-render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "base/log.h"

namespace lipkit {

void SensorNoiseOptions::Register(OptionsItf *opts) {
  opts->Register("depth-noise", &depth_noise,
                 "Depth noise std-dev at --depth-noise-ref, mm (grows with depth^2)");
  opts->Register("depth-noise-ref", &depth_noise_ref,
                 "Reference depth for --depth-noise, mm");
  opts->Register("hole-fraction", &hole_fraction,
                 "Fraction of measured depth pixels dropped at random");
  opts->Register("grazing-angle", &grazing_angle,
                 "Surfaces seen beyond this angle return no depth, degrees");
  opts->Register("edge-jump", &edge_jump,
                 "Pixels beside a depth jump larger than this return no depth, mm");
  opts->Register("landmark-noise", &landmark_noise,
                 "Std-dev of 2D landmark noise, pixels");
  opts->Register("background-depth", &background_depth,
                 "Depth of a wall behind the head, mm (0: none)");
}

void SensorNoiseOptions::Validate() const {
  if (depth_noise < 0 || !(depth_noise_ref > 0) || hole_fraction < 0 ||
      hole_fraction >= 1 || grazing_angle <= 0 || grazing_angle > 90 ||
      edge_jump <= 0 || landmark_noise < 0 || background_depth < 0)
    LK_ERR << "sensor noise options out of range: " << ToString();
}

std::string SensorNoiseOptions::ToString() const {
  std::ostringstream os;
  os << "depth-noise=" << depth_noise << " depth-noise-ref=" << depth_noise_ref
     << " hole-fraction=" << hole_fraction << " grazing-angle=" << grazing_angle
     << " edge-jump=" << edge_jump << " landmark-noise=" << landmark_noise
     << " background-depth=" << background_depth;
  return os.str();
}

void PosedMesh(const BlendshapeModel &model, const VectorF &x,
               const RigidTransform &pose, MatrixF *verts) {
  MatrixF local;
  model.Evaluate(x, &local);
  Eigen::Matrix3f r = pose.rotation.cast<float>();
  Eigen::RowVector3f t = pose.translation.cast<float>().transpose();
  *verts = (local * r.transpose()).rowwise() + t;
}

void FaceRenderer::Render(const MatrixF &verts,
                          const std::vector<Triangle> &tris,
                          const MatrixF &colors, RgbImage *color) {
  const int32 w = cam_.width, h = cam_.height;
  const std::size_t np = static_cast<std::size_t>(w) * h;
  depth_.assign(np, 0.0f);
  normal_.assign(3 * np, 0.0f);
  // Interpolated attributes per pixel: albedo (3) and normal (3).
  std::vector<float> inv_z(np, 0.0f), attr(color ? 3 * np : 0, 0.0f);
  MatrixF normals;
  ComputeVertexNormals(verts, tris, &normals);
  const int32 nv = static_cast<int32>(verts.rows());
  std::vector<double> pu(nv), pv(nv);
  for (int32 i = 0; i < nv; ++i) {
    Vec3 p(verts(i, 0), verts(i, 1), verts(i, 2));
    if (p.z() < -1.0) {
      cam_.Project(p, &pu[i], &pv[i]);
    } else {
      pu[i] = pv[i] = std::numeric_limits<double>::quiet_NaN();
    }
  }
  const bool have_colors = colors.rows() == nv;
  for (const Triangle &t : tris) {
    double u0 = pu[t[0]], v0 = pv[t[0]], u1 = pu[t[1]], v1 = pv[t[1]],
           u2 = pu[t[2]], v2 = pv[t[2]];
    if (!std::isfinite(u0) || !std::isfinite(u1) || !std::isfinite(u2)) continue;
    // Image v runs down, so a triangle counter-clockwise seen from the
    // camera has negative area here; positive area means back-facing.
    double area = (u1 - u0) * (v2 - v0) - (u2 - u0) * (v1 - v0);
    if (area >= 0) continue;
    int32 x0 = std::max(0, static_cast<int32>(std::ceil(std::min({u0, u1, u2}))));
    int32 x1 = std::min(w - 1, static_cast<int32>(std::floor(std::max({u0, u1, u2}))));
    int32 y0 = std::max(0, static_cast<int32>(std::ceil(std::min({v0, v1, v2}))));
    int32 y1 = std::min(h - 1, static_cast<int32>(std::floor(std::max({v0, v1, v2}))));
    if (x0 > x1 || y0 > y1) continue;
    double iz0 = -1.0 / verts(t[0], 2), iz1 = -1.0 / verts(t[1], 2),
           iz2 = -1.0 / verts(t[2], 2);
    double inv_area = 1.0 / area;
    for (int32 y = y0; y <= y1; ++y) {
      for (int32 x = x0; x <= x1; ++x) {
        // Barycentric weights from edge functions (screen space).
        double b0 = ((u1 - x) * (v2 - y) - (u2 - x) * (v1 - y)) * inv_area;
        double b1 = ((u2 - x) * (v0 - y) - (u0 - x) * (v2 - y)) * inv_area;
        double b2 = 1.0 - b0 - b1;
        if (b0 < 0 || b1 < 0 || b2 < 0) continue;
        // 1/depth is linear in screen space: perspective-correct depth.
        double iz = b0 * iz0 + b1 * iz1 + b2 * iz2;
        std::size_t p = static_cast<std::size_t>(y) * w + x;
        if (iz <= inv_z[p]) continue;
        inv_z[p] = static_cast<float>(iz);
        depth_[p] = static_cast<float>(1.0 / iz);
        // Perspective-correct weights for the other attributes.
        double c0 = b0 * iz0 / iz, c1 = b1 * iz1 / iz, c2 = 1.0 - c0 - c1;
        for (int c = 0; c < 3; ++c) {
          normal_[3 * p + c] = static_cast<float>(
              c0 * normals(t[0], c) + c1 * normals(t[1], c) + c2 * normals(t[2], c));
          if (color) {
            attr[3 * p + c] = have_colors
                ? static_cast<float>(c0 * colors(t[0], c) + c1 * colors(t[1], c) +
                                     c2 * colors(t[2], c))
                : (c == 0 ? 0.86f : c == 1 ? 0.67f : 0.56f);
          }
        }
      }
    }
  }
  if (!color) return;
  color->Resize(w, h, 3);
  // Light from above and to the left of the camera, plus ambient.
  Vec3 light = Vec3(-0.3, 0.5, 1.0).normalized();
  for (int32 y = 0; y < h; ++y)
    for (int32 x = 0; x < w; ++x) {
      std::size_t p = static_cast<std::size_t>(y) * w + x;
      float rgb[3];
      if (depth_[p] > 0) {
        Vec3 n(normal_[3 * p], normal_[3 * p + 1], normal_[3 * p + 2]);
        double len = n.norm();
        if (len > 0) n /= len;
        Vec3 view = -cam_.Unproject(x, y, depth_[p]).normalized();
        double diff = std::max(0.0, n.dot(light));
        Vec3 half = (light + view).normalized();
        double spec = 0.12 * std::pow(std::max(0.0, n.dot(half)), 24.0);
        for (int c = 0; c < 3; ++c)
          rgb[c] = static_cast<float>(attr[3 * p + c] * (0.28 + 0.72 * diff) + spec);
      } else {
        float g = 0.22f + 0.12f * y / h;  // a plain studio backdrop
        rgb[0] = rgb[1] = g;
        rgb[2] = g + 0.03f;
      }
      for (int c = 0; c < 3; ++c)
        color->At(x, y, c) = static_cast<uint8>(
            std::lround(255.0f * std::min(1.0f, std::max(0.0f, rgb[c]))));
    }
}

void FaceRenderer::NoisyDepth(const SensorNoiseOptions &opts, std::mt19937 *rng,
                              DepthImage *out) const {
  opts.Validate();
  const int32 w = cam_.width, h = cam_.height;
  out->Resize(w, h, 1);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  std::uniform_real_distribution<float> unif(0.0f, 1.0f);
  const double cos_max = std::cos(opts.grazing_angle * M_PI / 180.0);
  auto depth_at = [&](int32 x, int32 y) {
    float d = depth_[static_cast<std::size_t>(y) * w + x];
    return d > 0 ? d : opts.background_depth;
  };
  for (int32 y = 0; y < h; ++y)
    for (int32 x = 0; x < w; ++x) {
      std::size_t p = static_cast<std::size_t>(y) * w + x;
      float d = depth_at(x, y);
      if (d <= 0) continue;
      bool face = depth_[p] > 0;
      if (face) {
        Vec3 n(normal_[3 * p], normal_[3 * p + 1], normal_[3 * p + 2]);
        Vec3 view = -cam_.Unproject(x, y, d);
        double c = std::fabs(n.dot(view)) / (n.norm() * view.norm() + 1e-12);
        if (c < cos_max) continue;
      }
      bool edge = false;
      for (int k = 0; k < 4 && !edge; ++k) {
        int32 xx = x + (k == 0) - (k == 1), yy = y + (k == 2) - (k == 3);
        if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
        float dn = depth_at(xx, yy);
        edge = dn <= 0 || std::fabs(dn - d) > opts.edge_jump;
      }
      if (edge) continue;
      if (unif(*rng) < opts.hole_fraction) continue;
      float rel = d / opts.depth_noise_ref;
      float noisy = d + opts.depth_noise * rel * rel * gauss(*rng);
      long q = std::lround(noisy / cam_.depth_scale);
      out->data[p] = static_cast<uint16>(std::max(0L, std::min(65535L, q)));
    }
}

void RenderPortrait(const BlendshapeModel &model, const VectorF &x, const RigidTransform &pose,
                    int32 width, int32 height, double yaw_deg, RgbImage *img) {
  Camera cam;
  cam.width = width;
  cam.height = height;
  cam.fx = cam.fy = 2.2 * std::min(width, height);
  cam.cx = 0.5 * (width - 1);
  cam.cy = 0.5 * (height - 1);
  // Centre the face (the neutral's bounding box) in front of the camera.
  Vec3 lo(1e30, 1e30, 1e30), hi(-1e30, -1e30, -1e30);
  for (int32 i = 0; i < model.NumVertices(); ++i)
    for (int d = 0; d < 3; ++d) {
      lo(d) = std::min<double>(lo(d), model.Neutral()(i, d));
      hi(d) = std::max<double>(hi(d), model.Neutral()(i, d));
    }
  Vec3 centre = 0.5 * (lo + hi);
  RigidTransform view;
  view.rotation = RotationFromVector(Vec3(0, yaw_deg * M_PI / 180.0, 0)) * pose.rotation;
  view.translation = Vec3(0, 0, -600.0) - view.rotation * centre;
  MatrixF verts;
  PosedMesh(model, x, view, &verts);
  FaceRenderer r(cam);
  r.Render(verts, model.Triangles(), model.Colors(), img);
}

void HConcat(const std::vector<RgbImage> &parts, RgbImage *out) {
  int32 w = 0, h = parts.empty() ? 0 : parts[0].height;
  for (const RgbImage &p : parts) {
    LK_ASSERT(p.height == h && p.channels == 3);
    w += p.width;
  }
  out->Resize(w, h, 3);
  int32 x0 = 0;
  for (const RgbImage &p : parts) {
    for (int32 y = 0; y < h; ++y)
      std::copy(&p.data[static_cast<std::size_t>(y) * p.width * 3],
                &p.data[static_cast<std::size_t>(y + 1) * p.width * 3], &out->At(x0, y, 0));
    x0 += p.width;
  }
}

void ProjectLandmarks(const MatrixF &verts, const std::vector<int32> &landmarks,
                      const Camera &cam, float noise_px, std::mt19937 *rng,
                      VectorF *uv) {
  uv->resize(2 * landmarks.size());
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  for (std::size_t j = 0; j < landmarks.size(); ++j) {
    int32 i = landmarks[j];
    double u, v;
    cam.Project(Vec3(verts(i, 0), verts(i, 1), verts(i, 2)), &u, &v);
    if (noise_px > 0) {
      u += noise_px * gauss(*rng);
      v += noise_px * gauss(*rng);
    }
    (*uv)(2 * j) = static_cast<float>(u);
    (*uv)(2 * j + 1) = static_cast<float>(v);
  }
}

}  // namespace lipkit
