// face/face-tracker.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/face-tracker.h"

#include <Eigen/Dense>
#include <cblas.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "base/log.h"

namespace lipkit {

void TrackerOptions::Register(OptionsItf *o) {
  o->Register("icp-iters", &icp_iters, "Rigid point-to-plane Gauss-Newton steps per pass");
  o->Register("passes", &passes, "Alternations of the rigid and the BSC solve per frame");
  o->Register("bsc-iters", &bsc_iters, "Gauss-Newton steps of the BSC solve per pass");
  o->Register("gs-sweeps", &gs_sweeps, "Gauss-Seidel sweeps per BSC Gauss-Newton step");
  o->Register("max-pair-dist", &max_pair_dist, "ICP pairs farther apart are rejected, mm");
  o->Register("max-normal-angle", &max_normal_angle,
              "ICP pairs whose model and data normals differ more are rejected, degrees");
  o->Register("max-points", &max_points, "Model vertices used for the depth term");
  o->Register("normal-radius", &normal_radius, "Half-size of the plane-fit window for depth normals, px");
  o->Register("visibility-cell", &visibility_cell,
              "Cell size of the self-occlusion test, px");
  o->Register("depth-weight", &depth_weight, "w_d: weight of the point-to-plane term, per mm^2");
  o->Register("landmark-weight", &landmark_weight, "w_l: weight of the 2D landmark term, per px^2");
  o->Register("l1-weight", &l1_weight, "w_r: weight of the L1 term on the BSCs");
  o->Register("l1-pair-scale", &l1_pair_scale,
              "Factor on the L1 weight of each half of a Left/Right pair of shapes");
  o->Register("temporal-weight", &temporal_weight,
              "Weight of ||x - x_prev||^2 on frames with depth");
  o->Register("temporal-weight-no-depth", &temporal_weight_no_depth,
              "Weight of ||x - x_prev||^2 on frames with landmarks only");
  o->Register("min-pairs", &min_pairs,
              "Fewer depth pairs than this, without landmarks, means the face is lost");
}

void TrackerOptions::Validate() const {
  if (icp_iters < 0 || passes < 1 || bsc_iters < 0 || gs_sweeps < 1)
    LK_ERR << "iteration counts out of range: " << ToString();
  if (!(max_pair_dist > 0) || !(max_normal_angle > 0 && max_normal_angle <= 180) ||
      max_points < 10 || normal_radius < 1 || normal_radius > 20 || visibility_cell < 1)
    LK_ERR << "pair rejection options out of range: " << ToString();
  if (depth_weight < 0 || landmark_weight < 0 || l1_weight < 0 || temporal_weight < 0 ||
      temporal_weight_no_depth < 0 ||
      depth_weight + landmark_weight <= 0 || l1_pair_scale < 0)
    LK_ERR << "weights must be >= 0 and w_d + w_l > 0: " << ToString();
}

std::string TrackerOptions::ToString() const {
  std::ostringstream os;
  os << "icp-iters=" << icp_iters << " passes=" << passes << " bsc-iters=" << bsc_iters
     << " gs-sweeps=" << gs_sweeps << " max-pair-dist=" << max_pair_dist
     << " max-normal-angle=" << max_normal_angle << " max-points=" << max_points
     << " normal-radius=" << normal_radius << " visibility-cell=" << visibility_cell
     << " depth-weight=" << depth_weight
     << " landmark-weight=" << landmark_weight << " l1-weight=" << l1_weight
     << " l1-pair-scale=" << l1_pair_scale
     << " temporal-weight=" << temporal_weight
     << " temporal-weight-no-depth=" << temporal_weight_no_depth
     << " min-pairs=" << min_pairs;
  return os.str();
}

bool DepthNormalAt(const DepthImage &depth, const Camera &cam, int32 u, int32 v,
                   int32 radius, Vec3 *point, Vec3 *normal) {
  double d0 = depth.At(u, v) * cam.depth_scale;
  if (d0 <= 0) return false;
  // Least-squares plane d(u, v) = a + b du + c dv over the window, then the
  // normal of the surface P(u, v) = d(u, v) ray(u, v).
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  int32 n = 0;
  const int32 step = radius >= 3 ? 2 : 1;
  for (int32 dv = -radius; dv <= radius; dv += step) {
    int32 y = v + dv;
    if (y < 0 || y >= depth.height) continue;
    for (int32 du = -radius; du <= radius; du += step) {
      int32 x = u + du;
      if (x < 0 || x >= depth.width) continue;
      double d = depth.At(x, y) * cam.depth_scale;
      if (d <= 0 || std::fabs(d - d0) > 10.0) continue;
      Eigen::Vector3d f(1.0, du, dv);
      h += f * f.transpose();
      g += f * (d - d0);
      ++n;
    }
  }
  if (n < 8) return false;
  Eigen::Vector3d abc = h.ldlt().solve(g);
  double dc = d0 + abc(0);
  if (!(dc > 0)) return false;
  Vec3 ray((u - cam.cx) / cam.fx, -(v - cam.cy) / cam.fy, -1.0);
  Vec3 pu = abc(1) * ray + dc * Vec3(1.0 / cam.fx, 0, 0);
  Vec3 pv = abc(2) * ray + dc * Vec3(0, -1.0 / cam.fy, 0);
  Vec3 nn = pu.cross(pv);
  double len = nn.norm();
  if (!(len > 0)) return false;
  nn /= len;
  *point = cam.Unproject(u, v, d0);
  if (nn.dot(*point) > 0) nn = -nn;  // towards the camera
  *normal = nn;
  return true;
}

FaceTracker::FaceTracker(const BlendshapeModel &model, const Camera &cam,
                         const TrackerOptions &opts)
    : model_(model), cam_(cam), opts_(opts) {
  opts_.Validate();
  cam_.Check();
  if (model.NumLandmarks() < 6)
    LK_ERR << "the face model needs at least 6 landmarks, it has " << model.NumLandmarks();
  int32 nv = model.NumVertices();
  int32 stride = std::max(1, (nv + opts_.max_points - 1) / opts_.max_points);
  for (int32 i = 0; i < nv; i += stride) sample_.push_back(i);
  const auto &names = model.Names();
  half_l1_.assign(model.NumShapes(), 0.5 * opts_.l1_weight);
  for (int32 k = 0; k < model.NumShapes(); ++k) {
    const std::string &nk = names[k];
    std::string other;
    if (nk.size() > 4 && nk.compare(nk.size() - 4, 4, "Left") == 0)
      other = nk.substr(0, nk.size() - 4) + "Right";
    else if (nk.size() > 5 && nk.compare(nk.size() - 5, 5, "Right") == 0)
      other = nk.substr(0, nk.size() - 5) + "Left";
    if (!other.empty() && std::find(names.begin(), names.end(), other) != names.end())
      half_l1_[k] *= opts_.l1_pair_scale;
  }
  Reset();
}

void FaceTracker::Reset() {
  x_ = VectorF::Zero(model_.NumShapes());
  pose_ = RigidTransform();
  initialised_ = false;
}

void FaceTracker::PosedVertices(const VectorF &x, const RigidTransform &pose) {
  MatrixF local, nloc;
  model_.Evaluate(x, &local);
  ComputeVertexNormals(local, model_.Triangles(), &nloc);
  Eigen::Matrix3f r = pose.rotation.cast<float>();
  Eigen::RowVector3f t = pose.translation.cast<float>().transpose();
  posed_ = (local * r.transpose()).rowwise() + t;
  normals_ = nloc * r.transpose();
  UpdateVisibility();
}

void FaceTracker::UpdateVisibility() {
  // A point z-buffer over coarse cells: every vertex (not only the sampled
  // ones) marks its cell with its depth, so that a hidden surface (the
  // mouth cavity behind the chin, a cheek behind the nose) sees the nearer
  // one in the same cell.
  const int32 cs = opts_.visibility_cell;
  const int32 cw = cam_.width / cs + 1, ch = cam_.height / cs + 1;
  cell_depth_.assign(static_cast<std::size_t>(cw) * ch, 1e30f);
  const int32 nv = static_cast<int32>(posed_.rows());
  std::vector<int32> cell(nv, -1);
  for (int32 i = 0; i < nv; ++i) {
    float z = posed_(i, 2);
    if (z > -1.0f) continue;
    double u, v;
    cam_.Project(Vec3(posed_(i, 0), posed_(i, 1), z), &u, &v);
    int32 cx = static_cast<int32>(std::floor(u / cs)), cy = static_cast<int32>(std::floor(v / cs));
    if (cx < 0 || cy < 0 || cx >= cw || cy >= ch) continue;
    cell[i] = cy * cw + cx;
    cell_depth_[cell[i]] = std::min(cell_depth_[cell[i]], -z);
  }
  visible_.assign(nv, 0);
  for (int32 i = 0; i < nv; ++i)
    visible_[i] = cell[i] >= 0 && -posed_(i, 2) < cell_depth_[cell[i]] + 4.0f;
}

void FaceTracker::FindPairs(const DepthImage &depth, std::vector<Pair> *pairs) {
  pairs->clear();
  const double cos_max = std::cos(opts_.max_normal_angle * M_PI / 180.0);
  const double max_d2 = opts_.max_pair_dist * opts_.max_pair_dist;
  for (int32 i : sample_) {
    if (!visible_[i]) continue;
    Vec3 p(posed_(i, 0), posed_(i, 1), posed_(i, 2));
    Vec3 nm(normals_(i, 0), normals_(i, 1), normals_(i, 2));
    if (p.z() > -1.0 || nm.dot(-p) <= 0) continue;  // behind or back-facing
    double u, v;
    cam_.Project(p, &u, &v);
    int32 iu = static_cast<int32>(std::lround(u)), iv = static_cast<int32>(std::lround(v));
    if (iu < 0 || iv < 0 || iu >= cam_.width || iv >= cam_.height) continue;
    if (depth.At(iu, iv) == 0) continue;
    Vec3 q, nd;
    if (!CachedNormal(depth, iu, iv, &q, &nd)) continue;
    if ((p - q).squaredNorm() > max_d2) continue;
    if (nd.dot(nm) < cos_max) continue;
    pairs->push_back({i, q, nd});
  }
}

bool FaceTracker::CachedNormal(const DepthImage &depth, int32 u, int32 v, Vec3 *q, Vec3 *n) {
  const std::size_t np = static_cast<std::size_t>(cam_.width) * cam_.height;
  if (normal_stamp_.size() != np) {
    normal_stamp_.assign(np, 0);
    normal_cache_.assign(6 * np, 0.0f);
  }
  const std::size_t p = static_cast<std::size_t>(v) * cam_.width + u;
  float *c = &normal_cache_[6 * p];
  if (normal_stamp_[p] != frame_id_) {
    normal_stamp_[p] = frame_id_;
    if (DepthNormalAt(depth, cam_, u, v, opts_.normal_radius, q, n)) {
      for (int d = 0; d < 3; ++d) c[d] = static_cast<float>((*q)(d)), c[3 + d] = static_cast<float>((*n)(d));
    } else {
      c[3] = std::numeric_limits<float>::quiet_NaN();
    }
  }
  if (std::isnan(c[3])) return false;
  *q = Vec3(c[0], c[1], c[2]);
  *n = Vec3(c[3], c[4], c[5]);
  return true;
}

int32 FaceTracker::ValidLandmarks(const VectorF *uv) const {
  if (!uv) return 0;
  int32 n = 0;
  for (int32 j = 0; j < model_.NumLandmarks(); ++j)
    n += std::isfinite((*uv)(2 * j)) && std::isfinite((*uv)(2 * j + 1));
  return n;
}

bool FaceTracker::InitFromLandmarks(const VectorF &uv, const DepthImage *depth) {
  MatrixF local;
  model_.Evaluate(x_, &local);
  const auto &lm = model_.Landmarks();
  // Scale from the spread of the landmarks, position from their centroid.
  double uc = 0, vc = 0, n = 0;
  Vec3 mc = Vec3::Zero();
  for (std::size_t j = 0; j < lm.size(); ++j) {
    if (!std::isfinite(uv(2 * j)) || !std::isfinite(uv(2 * j + 1))) continue;
    uc += uv(2 * j);
    vc += uv(2 * j + 1);
    mc += Vec3(local(lm[j], 0), local(lm[j], 1), local(lm[j], 2));
    n += 1;
  }
  uc /= n;
  vc /= n;
  mc /= n;
  double si = 0, sm = 0;
  for (std::size_t j = 0; j < lm.size(); ++j) {
    if (!std::isfinite(uv(2 * j)) || !std::isfinite(uv(2 * j + 1))) continue;
    si += std::hypot(uv(2 * j) - uc, uv(2 * j + 1) - vc);
    sm += std::hypot(local(lm[j], 0) - mc.x(), local(lm[j], 1) - mc.y());
  }
  if (!(si > 0)) return false;
  double d = 0.5 * (cam_.fx + cam_.fy) * sm / si;
  pose_ = RigidTransform();
  pose_.translation = cam_.Unproject(uc, vc, d) - mc;
  initialised_ = true;
  SolveRigid(nullptr, &uv, 15);
  if (depth) {
    // Landmarks fix the distance only through the face's size, which is
    // the model's and not the subject's: a head 8% larger than the model
    // is placed 8% (about 50 mm) too far, beyond max_pair_dist, and ICP
    // then finds no pairs at all.  The depth under the landmarks fixes it:
    // slide the face along the viewing ray by the median depth difference.
    PosedVertices(x_, pose_);
    std::vector<double> dz;
    for (std::size_t j = 0; j < lm.size(); ++j) {
      if (!std::isfinite(uv(2 * j)) || !std::isfinite(uv(2 * j + 1))) continue;
      int32 iu = static_cast<int32>(std::lround(uv(2 * j)));
      int32 iv = static_cast<int32>(std::lround(uv(2 * j + 1)));
      if (iu < 0 || iv < 0 || iu >= cam_.width || iv >= cam_.height) continue;
      double dd = depth->At(iu, iv) * cam_.depth_scale;
      if (dd <= 0) continue;
      dz.push_back(dd + posed_(lm[j], 2));  // data depth minus model depth
    }
    if (dz.size() >= 6) {
      std::nth_element(dz.begin(), dz.begin() + dz.size() / 2, dz.end());
      double shift = dz[dz.size() / 2];
      Vec3 t = pose_.translation;
      if (std::fabs(shift) > 1.0 && t.z() < -1.0) {
        // Along the ray through the origin of the model: the projection
        // of the face stays where the landmarks put it.
        pose_.translation = t * ((-t.z() + shift) / -t.z());
        SolveRigid(depth, &uv, 15);
      }
    }
  }
  FrameResult r;
  Residuals(nullptr, &uv, &r);
  return r.landmark_rms < 8.0;
}

void FaceTracker::SolveRigid(const DepthImage *depth, const VectorF *uv, int32 iters) {
  PosedVertices(x_, pose_);
  MatrixF local = posed_;  // reconstruct model-space points once
  {
    Eigen::Matrix3f rt = pose_.rotation.cast<float>().transpose();
    Eigen::RowVector3f t = pose_.translation.cast<float>().transpose();
    local = (posed_.rowwise() - t) * rt.transpose();
  }
  MatrixF nlocal = normals_ * pose_.rotation.cast<float>();
  const auto &lm = model_.Landmarks();
  for (int32 it = 0; it < iters; ++it) {
    Eigen::Matrix3f r = pose_.rotation.cast<float>();
    Eigen::RowVector3f t = pose_.translation.cast<float>().transpose();
    posed_ = (local * r.transpose()).rowwise() + t;
    normals_ = nlocal * r.transpose();
    Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    int32 rows = 0;
    if (depth && opts_.depth_weight > 0) {
      FindPairs(*depth, &pairs_);
      for (const Pair &pr : pairs_) {
        Vec3 p(posed_(pr.vertex, 0), posed_(pr.vertex, 1), posed_(pr.vertex, 2));
        Eigen::Matrix<double, 6, 1> j;
        j << p.cross(pr.normal), pr.normal;
        double res = pr.normal.dot(p - pr.target);
        h += opts_.depth_weight * j * j.transpose();
        g += opts_.depth_weight * j * res;
        ++rows;
      }
    }
    if (uv && opts_.landmark_weight > 0) {
      for (std::size_t k = 0; k < lm.size(); ++k) {
        double uo = (*uv)(2 * k), vo = (*uv)(2 * k + 1);
        if (!std::isfinite(uo) || !std::isfinite(vo)) continue;
        Vec3 p(posed_(lm[k], 0), posed_(lm[k], 1), posed_(lm[k], 2));
        if (p.z() > -1.0) continue;
        double pj[2][3], u, v;
        cam_.ProjectJacobian(p, pj);
        cam_.Project(p, &u, &v);
        double res[2] = {u - uo, v - vo};
        for (int a = 0; a < 2; ++a) {
          Vec3 jp(pj[a][0], pj[a][1], pj[a][2]);
          // d(R p + t) = w x p + dt, so d/dw of jp . (w x p) is p x jp.
          Eigen::Matrix<double, 6, 1> j;
          j << p.cross(jp), jp;
          h += opts_.landmark_weight * j * j.transpose();
          g += opts_.landmark_weight * j * res[a];
        }
        rows += 2;
      }
    }
    if (rows < 6) break;
    // A tiny damping keeps the step defined when the data constrain a
    // direction poorly (e.g. landmarks alone and the depth along the ray).
    for (int k = 0; k < 6; ++k) h(k, k) += 1e-6 * (h(k, k) + 1.0);
    Eigen::Matrix<double, 6, 1> step = -h.ldlt().solve(g);
    if (!step.allFinite()) break;
    pose_.ComposeLeft(step.head<3>(), step.tail<3>());
    if (step.head<3>().norm() < 1e-6 && step.tail<3>().norm() < 1e-4) break;
  }
  Eigen::Matrix3f r = pose_.rotation.cast<float>();
  Eigen::RowVector3f t = pose_.translation.cast<float>().transpose();
  posed_ = (local * r.transpose()).rowwise() + t;
  normals_ = nlocal * r.transpose();
}

void FaceTracker::SolveBsc(const DepthImage *depth, const VectorF *uv,
                           const VectorF &x_prev) {
  const int32 ns = model_.NumShapes();
  const MatrixF &b = model_.Deltas();
  const auto &lm = model_.Landmarks();
  const Mat3 rot = pose_.rotation;
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m;
  Eigen::VectorXf c;
  for (int32 it = 0; it < opts_.bsc_iters; ++it) {
    PosedVertices(x_, pose_);
    int32 np = 0;
    if (depth && opts_.depth_weight > 0) {
      FindPairs(*depth, &pairs_);
      np = static_cast<int32>(pairs_.size());
    }
    int32 nl = uv && opts_.landmark_weight > 0 ? static_cast<int32>(lm.size()) : 0;
    m.resize(np + 2 * nl, ns);
    c.resize(np + 2 * nl);
    int32 row = 0;
    const float swd = std::sqrt(opts_.depth_weight), swl = std::sqrt(opts_.landmark_weight);
    // Rows are scaled by sqrt(weight) so that A = M^T M, g = M^T c, and the
    // residual of row r at x' is c_r + M_r x'.
    for (int32 k = 0; k < np; ++k) {
      const Pair &pr = pairs_[k];
      int32 i = pr.vertex;
      Vec3 p(posed_(i, 0), posed_(i, 1), posed_(i, 2));
      Vec3 w = rot.transpose() * pr.normal;
      m.row(row) = swd * (static_cast<float>(w.x()) * b.row(3 * i) +
                          static_cast<float>(w.y()) * b.row(3 * i + 1) +
                          static_cast<float>(w.z()) * b.row(3 * i + 2));
      c(row) = swd * static_cast<float>(pr.normal.dot(p - pr.target)) - m.row(row).dot(x_);
      ++row;
    }
    for (int32 k = 0; k < nl; ++k) {
      double uo = (*uv)(2 * k), vo = (*uv)(2 * k + 1);
      if (!std::isfinite(uo) || !std::isfinite(vo)) continue;
      int32 i = lm[k];
      Vec3 p(posed_(i, 0), posed_(i, 1), posed_(i, 2));
      if (p.z() > -1.0) continue;
      double pj[2][3], u, v;
      cam_.ProjectJacobian(p, pj);
      cam_.Project(p, &u, &v);
      double res[2] = {u - uo, v - vo};
      for (int a = 0; a < 2; ++a) {
        Vec3 w = rot.transpose() * Vec3(pj[a][0], pj[a][1], pj[a][2]);
        m.row(row) = swl * (static_cast<float>(w.x()) * b.row(3 * i) +
                            static_cast<float>(w.y()) * b.row(3 * i + 1) +
                            static_cast<float>(w.z()) * b.row(3 * i + 2));
        c(row) = swl * static_cast<float>(res[a]) - m.row(row).dot(x_);
        ++row;
      }
    }
    const double wt = depth ? opts_.temporal_weight : opts_.temporal_weight_no_depth;
    if (row == 0 && wt == 0) return;
    // A = M^T M and g = M^T c through BLAS (ssyrk fills the upper triangle).
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> af(ns, ns);
    Eigen::VectorXf gf(ns);
    cblas_ssyrk(CblasRowMajor, CblasUpper, CblasTrans, ns, row, 1.0f, m.data(), ns, 0.0f,
                af.data(), ns);
    cblas_sgemv(CblasRowMajor, CblasTrans, row, ns, 1.0f, m.data(), ns, c.data(), 1, 0.0f,
                gf.data(), 1);
    Eigen::MatrixXd a(ns, ns);
    Eigen::VectorXd g(ns);
    for (int32 i = 0; i < ns; ++i) {
      g(i) = gf(i);
      for (int32 j = i; j < ns; ++j) a(i, j) = a(j, i) = af(i, j);
      // The temporal prior wt ||x - x_prev||^2 (x_prev: last frame's result).
      a(i, i) += wt;
      g(i) -= wt * x_prev(i);
    }
    // Gauss-Seidel on the normal equations with the box [0, 1] and the
    // (linear, since x >= 0) L1 term: minimising over x_k alone gives
    //   x_k = clamp(-(g_k + sum_{j != k} A_kj x_j + w_r / 2) / A_kk, 0, 1).
    Eigen::VectorXd x = x_.cast<double>();
    for (int32 sweep = 0; sweep < opts_.gs_sweeps; ++sweep) {
      double change = 0;
      for (int32 k = 0; k < ns; ++k) {
        double akk = a(k, k);
        double xk;
        if (akk < 1e-9) {
          xk = 0;  // a shape the data cannot see stays off
        } else {
          // Plain loop: GCC 12 warns spuriously on Eigen's AVX-512 reductions.
          const double *ak = a.data() + static_cast<std::size_t>(k) * ns;  // column k
          double rest = g(k) - akk * x(k);
          for (int32 j = 0; j < ns; ++j) rest += ak[j] * x(j);
          xk = std::min(1.0, std::max(0.0, -(rest + half_l1_[k]) / akk));
        }
        change = std::max(change, std::fabs(xk - x(k)));
        x(k) = xk;
      }
      if (change < 1e-5) break;
    }
    double moved = 0;
    for (int32 k = 0; k < ns; ++k) {
      moved = std::max(moved, std::fabs(x(k) - x_(k)));
      x_(k) = static_cast<float>(x(k));
    }
    if (moved < 1e-4) break;
  }
}

void FaceTracker::Residuals(const DepthImage *depth, const VectorF *uv, FrameResult *r) {
  PosedVertices(x_, pose_);
  double sd = 0, sl = 0;
  int32 nl = 0;
  r->num_pairs = 0;
  if (depth) {
    FindPairs(*depth, &pairs_);
    for (const Pair &pr : pairs_) {
      Vec3 p(posed_(pr.vertex, 0), posed_(pr.vertex, 1), posed_(pr.vertex, 2));
      double e = pr.normal.dot(p - pr.target);
      sd += e * e;
    }
    r->num_pairs = static_cast<int32>(pairs_.size());
  }
  if (uv) {
    const auto &lm = model_.Landmarks();
    for (std::size_t k = 0; k < lm.size(); ++k) {
      double uo = (*uv)(2 * k), vo = (*uv)(2 * k + 1);
      if (!std::isfinite(uo) || !std::isfinite(vo)) continue;
      double u, v;
      cam_.Project(Vec3(posed_(lm[k], 0), posed_(lm[k], 1), posed_(lm[k], 2)), &u, &v);
      sl += (u - uo) * (u - uo) + (v - vo) * (v - vo);
      ++nl;
    }
  }
  r->depth_rms = r->num_pairs ? static_cast<float>(std::sqrt(sd / r->num_pairs)) : 0.0f;
  r->landmark_rms = nl ? static_cast<float>(std::sqrt(sl / nl)) : 0.0f;
}

void FaceTracker::CheckInputs(const DepthImage *depth, const VectorF *landmarks) const {
  if (depth && (depth->width != cam_.width || depth->height != cam_.height))
    LK_ERR << "depth image is " << depth->width << " x " << depth->height
           << ", the camera is " << cam_.width << " x " << cam_.height;
  if (landmarks && landmarks->size() != 2 * model_.NumLandmarks())
    LK_ERR << "landmark row has " << landmarks->size() << " values, the model has "
           << model_.NumLandmarks() << " landmarks (expected " << 2 * model_.NumLandmarks()
           << ")";
}

FrameResult FaceTracker::Track(const DepthImage *depth, const VectorF *landmarks) {
  CheckInputs(depth, landmarks);
  const bool have_lm = ValidLandmarks(landmarks) >= 6;
  VectorF x_prev = x_;
  RigidTransform pose_prev = pose_;
  return Solve(depth, have_lm ? landmarks : nullptr, x_prev, pose_prev);
}

FrameResult FaceTracker::TrackFrom(const DepthImage *depth, const VectorF *landmarks,
                                   const VectorF &x_prior, const RigidTransform &pose_init,
                                   bool fix_pose) {
  CheckInputs(depth, landmarks);
  if (x_prior.size() != model_.NumShapes())
    LK_ERR << "prior has " << x_prior.size() << " BSCs, the model " << model_.NumShapes();
  x_ = x_prior;
  pose_ = pose_init;
  initialised_ = true;
  fix_pose_ = fix_pose;
  const bool have_lm = ValidLandmarks(landmarks) >= 6;
  FrameResult r = Solve(depth, have_lm ? landmarks : nullptr, x_prior, pose_init);
  fix_pose_ = false;
  return r;
}

FrameResult FaceTracker::Solve(const DepthImage *depth, const VectorF *uv,
                               const VectorF &x_prev, const RigidTransform &pose_prev) {
  // A new frame: invalidate the normal cache (stamp 0 is never current).
  if (++frame_id_ == 0) {
    std::fill(normal_stamp_.begin(), normal_stamp_.end(), 0);
    frame_id_ = 1;
  }
  FrameResult lost;
  lost.x = x_prev;
  lost.pose = pose_prev;
  lost.status = FrameStatus::kLost;
  if (!depth && !uv) {
    initialised_ = false;
    return lost;
  }
  if (!initialised_) {
    if (!uv || !InitFromLandmarks(*uv, depth)) {
      x_ = x_prev;
      pose_ = pose_prev;
      initialised_ = false;
      return lost;
    }
  }
  for (int32 pass = 0; pass < opts_.passes; ++pass) {
    if (!fix_pose_) SolveRigid(depth, uv, opts_.icp_iters);
    SolveBsc(depth, uv, x_prev);
  }
  FrameResult r;
  Residuals(depth, uv, &r);
  bool depth_ok = depth && r.num_pairs >= opts_.min_pairs;
  // Landmarks far from the fitted face mean the fit has failed.
  bool lm_ok = uv && r.landmark_rms < 15.0;
  if (!depth_ok && !lm_ok) {
    x_ = x_prev;
    pose_ = pose_prev;
    initialised_ = false;
    return lost;
  }
  r.status = depth_ok && lm_ok ? FrameStatus::kDepthAndLandmarks
             : lm_ok           ? FrameStatus::kLandmarksOnly
                               : FrameStatus::kDepthOnly;
  r.x = x_;
  r.pose = pose_;
  return r;
}

RigidTransform InterpolatePose(const RigidTransform &a, const RigidTransform &b, double s) {
  RigidTransform r;
  Vec3 w = VectorFromRotation(a.rotation.transpose() * b.rotation);
  r.rotation = a.rotation * RotationFromVector(s * w);
  r.translation = (1 - s) * a.translation + s * b.translation;
  return r;
}

void TrackUtterance(const BlendshapeModel &model, const Camera &cam,
                    const TrackerOptions &opts, const MatrixF &landmarks,
                    const DepthLoader &load_depth, std::vector<FrameResult> *results) {
  const int32 nf = static_cast<int32>(landmarks.rows());
  results->assign(nf, FrameResult());
  std::vector<char> done(nf, 0);
  FaceTracker tracker(model, cam, opts);
  DepthImage depth;
  // Pass 1: the frames with depth, in order.
  for (int32 t = 0; t < nf; ++t) {
    if (!load_depth(t, &depth)) continue;
    VectorF uv = landmarks.row(t).transpose();
    (*results)[t] = tracker.Track(&depth, &uv);
    done[t] = (*results)[t].status != FrameStatus::kLost ? 1 : 2;
  }
  // Pass 2: the rest, from landmarks, between their depth neighbours.
  FaceTracker lm_tracker(model, cam, opts);
  int32 prev = -1;
  for (int32 t = 0; t < nf; ++t) {
    if (done[t] == 1) {
      prev = t;
      continue;
    }
    if (done[t] == 2) continue;  // a depth frame that was lost stays lost
    int32 next = t + 1;
    while (next < nf && done[next] != 1) ++next;
    if (next >= nf) next = -1;
    // The nearest good neighbours within half a second.
    const int32 max_gap = 30;
    bool have_prev = prev >= 0 && t - prev <= max_gap;
    bool have_next = next >= 0 && next - t <= max_gap;
    VectorF uv = landmarks.row(t).transpose();
    if (!have_prev && !have_next) {
      (*results)[t] = lm_tracker.Track(nullptr, &uv);
      continue;
    }
    VectorF x0;
    RigidTransform p0;
    if (have_prev && have_next) {
      double s = static_cast<double>(t - prev) / (next - prev);
      const FrameResult &a = (*results)[prev], &b = (*results)[next];
      x0 = (1 - s) * a.x + s * b.x;
      p0 = InterpolatePose(a.pose, b.pose, s);
    } else {
      const FrameResult &a = (*results)[have_prev ? prev : next];
      x0 = a.x;
      p0 = a.pose;
    }
    // Between two depth frames the interpolated pose is better than what
    // 2D landmarks alone determine (rotation in depth), so it is kept.
    FrameResult r = lm_tracker.TrackFrom(nullptr, &uv, x0, p0, have_prev && have_next);
    if (r.status == FrameStatus::kLost) {
      // No usable landmarks: keep the interpolation, still marked lost.
      r.x = x0;
      r.pose = p0;
    }
    (*results)[t] = r;
  }
}

}  // namespace lipkit
