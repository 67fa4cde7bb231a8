// face/personalize.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/personalize.h"

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <set>

#include "base/log.h"
#include "face/png-io.h"

namespace lipkit {

void PersonalizeOptions::Register(OptionsItf *o) {
  o->Register("rbf-spacing", &rbf_spacing, "Spacing of the smooth basis centres, mm");
  o->Register("neutral-ridge", &neutral_ridge,
              "Pull of the neutral correction towards zero (the generic face)");
  o->Register("delta-ridge", &delta_ridge,
              "Pull of each blendshape correction towards zero (the generic shape)");
  o->Register("iterations", &iterations, "Alternations of pose tracking and shape fitting");
  o->Register("frame-stride", &frame_stride, "Use every N-th depth frame");
  o->Register("fit-scale", &fit_scale,
              "Estimate the head's scale per axis before the smooth neutral correction");
}

void PersonalizeOptions::Validate() const {
  if (!(rbf_spacing >= 5) || neutral_ridge < 0 || delta_ridge < 0 || iterations < 1 ||
      frame_stride < 1)
    LK_ERR << "personalisation options out of range";
}

namespace {

// The smooth basis: Gaussian bumps on a grid over the neutral's (x, y).
struct RbfBasis {
  std::vector<Eigen::Vector2d> centres;
  double sigma;
  // phi(i, c) for every vertex, dense V x C (small: C ~ 150).
  Eigen::MatrixXd phi;
  RbfBasis(const MatrixF &neutral, double spacing) : sigma(spacing) {
    // Plain loops: GCC 12 warns spuriously on Eigen's AVX-512 min/max.
    double x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
    for (int32 i = 0; i < neutral.rows(); ++i) {
      x0 = std::min<double>(x0, neutral(i, 0));
      x1 = std::max<double>(x1, neutral(i, 0));
      y0 = std::min<double>(y0, neutral(i, 1));
      y1 = std::max<double>(y1, neutral(i, 1));
    }
    for (double y = y0; y <= y1 + 1e-9; y += spacing)
      for (double x = x0; x <= x1 + 1e-9; x += spacing) centres.emplace_back(x, y);
    phi.resize(neutral.rows(), centres.size());
    for (int32 i = 0; i < neutral.rows(); ++i)
      for (std::size_t c = 0; c < centres.size(); ++c) {
        double dx = neutral(i, 0) - centres[c].x(), dy = neutral(i, 1) - centres[c].y();
        phi(i, c) = std::exp(-0.5 * (dx * dx + dy * dy) / (sigma * sigma));
      }
  }
  int32 Size() const { return static_cast<int32>(centres.size()); }
  // The centres that matter for vertex i (phi > 1e-4): a Gaussian basis is
  // local, so the normal equations are built from short rows.
  std::vector<std::vector<std::pair<int32, double>>> active;
  void MakeActive() {
    active.assign(phi.rows(), {});
    for (int32 i = 0; i < phi.rows(); ++i)
      for (int32 c = 0; c < phi.cols(); ++c)
        if (phi(i, c) > 1e-4) active[i].emplace_back(c, phi(i, c));
  }
};

// Solves (A) x = b for symmetric positive definite A (lower triangle used)
// by Cholesky, in place.  Small systems (a few hundred unknowns); plain
// loops keep GCC's spurious AVX-512 warnings on Eigen's LDLT away.
void CholeskySolve(Eigen::MatrixXd *a, Eigen::VectorXd *b) {
  const int32 n = static_cast<int32>(a->rows());
  Eigen::MatrixXd &m = *a;
  for (int32 j = 0; j < n; ++j) {
    double d = m(j, j);
    for (int32 k = 0; k < j; ++k) d -= m(j, k) * m(j, k);
    if (!(d > 0)) LK_ERR << "personalisation normal equations are not positive definite";
    d = std::sqrt(d);
    m(j, j) = d;
    for (int32 i = j + 1; i < n; ++i) {
      double s = m(i, j);
      for (int32 k = 0; k < j; ++k) s -= m(i, k) * m(j, k);
      m(i, j) = s / d;
    }
  }
  Eigen::VectorXd &x = *b;
  for (int32 i = 0; i < n; ++i) {
    double s = x(i);
    for (int32 k = 0; k < i; ++k) s -= m(i, k) * x(k);
    x(i) = s / m(i, i);
  }
  for (int32 i = n - 1; i >= 0; --i) {
    double s = x(i);
    for (int32 k = i + 1; k < n; ++k) s -= m(k, i) * x(k);
    x(i) = s / m(i, i);
  }
}

// One observation of a vertex in model space: n . (v_i - q) and landmarks
// pi(R v_i + t) - u, both linear in a displacement of v_i after
// linearisation.  Each row: vertex, a 3-vector g and a target value r so
// that the residual is g . (v_i + dv_i) - r.
struct Row {
  int32 vertex;
  Eigen::Vector3d g;
  double r;
  double weight;
  int32 frame_group;  // which example (for the shape stage)
  VectorF x;          // the frame's known weights
};

void Observe(const BlendshapeModel &model, const Camera &cam, const TrackerOptions &topts,
             const RigidTransform &pose, const VectorF &x, const DepthImage *depth,
             const VectorF &uv, std::vector<Row> *rows, int32 group) {
  MatrixF local, n;
  model.Evaluate(x, &local);
  ComputeVertexNormals(local, model.Triangles(), &n);
  const Mat3 &r = pose.rotation;
  const double cos_max = std::cos(topts.max_normal_angle * M_PI / 180.0);
  // Visibility as the tracker tests it: nearest vertex per coarse cell.
  const int32 cs = topts.visibility_cell, cw = cam.width / cs + 1, ch = cam.height / cs + 1;
  std::vector<float> cell_depth(static_cast<std::size_t>(cw) * ch, 1e30f);
  std::vector<int32> cell(model.NumVertices(), -1);
  std::vector<Vec3> posed(model.NumVertices());
  for (int32 i = 0; i < model.NumVertices(); ++i) {
    posed[i] = pose.Apply(Vec3(local(i, 0), local(i, 1), local(i, 2)));
    if (posed[i].z() > -1) continue;
    double u, v;
    cam.Project(posed[i], &u, &v);
    int32 cx = static_cast<int32>(std::floor(u / cs)), cy = static_cast<int32>(std::floor(v / cs));
    if (cx < 0 || cy < 0 || cx >= cw || cy >= ch) continue;
    cell[i] = cy * cw + cx;
    cell_depth[cell[i]] = std::min(cell_depth[cell[i]], static_cast<float>(-posed[i].z()));
  }
  if (depth) {
    for (int32 i = 0; i < model.NumVertices(); ++i) {
      if (cell[i] < 0 || -posed[i].z() > cell_depth[cell[i]] + 4.0f) continue;
      Vec3 nm = r * Vec3(n(i, 0), n(i, 1), n(i, 2));
      if (nm.dot(-posed[i]) <= 0) continue;
      double u, v;
      cam.Project(posed[i], &u, &v);
      int32 iu = static_cast<int32>(std::lround(u)), iv = static_cast<int32>(std::lround(v));
      if (iu < 0 || iv < 0 || iu >= cam.width || iv >= cam.height || depth->At(iu, iv) == 0)
        continue;
      Vec3 q, nd;
      if (!DepthNormalAt(*depth, cam, iu, iv, topts.normal_radius, &q, &nd)) continue;
      if ((posed[i] - q).norm() > topts.max_pair_dist || nd.dot(nm) < cos_max) continue;
      // n . (R (v + dv) + t - q) = (R^T n) . dv + n . (p - q).
      Row row;
      row.vertex = i;
      row.g = r.transpose() * nd;
      row.r = -nd.dot(posed[i] - q);
      row.weight = topts.depth_weight;
      row.frame_group = group;
      row.x = x;
      rows->push_back(row);
    }
  }
  const auto &lm = model.Landmarks();
  for (std::size_t j = 0; j < lm.size(); ++j) {
    if (!std::isfinite(uv(2 * j)) || !std::isfinite(uv(2 * j + 1))) continue;
    const Vec3 &p = posed[lm[j]];
    double pj[2][3], u, v;
    cam.ProjectJacobian(p, pj);
    cam.Project(p, &u, &v);
    double res[2] = {u - uv(2 * j), v - uv(2 * j + 1)};
    for (int a = 0; a < 2; ++a) {
      Row row;
      row.vertex = lm[j];
      row.g = r.transpose() * Vec3(pj[a][0], pj[a][1], pj[a][2]);
      row.r = -res[a];
      row.weight = topts.landmark_weight;
      row.frame_group = group;
      row.x = x;
      rows->push_back(row);
    }
  }
}

}  // namespace

void PersonalizeModel(const BlendshapeModel &generic, const std::vector<ExpressionExample> &ex,
                      const PersonalizeOptions &opts, const TrackerOptions &topts,
                      BlendshapeModel *subject) {
  opts.Validate();
  *subject = generic;
  const int32 ns = generic.NumShapes(), nv = generic.NumVertices();
  RbfBasis basis(generic.Neutral(), opts.rbf_spacing);
  basis.MakeActive();
  const int32 nc = basis.Size();
  // Which shapes the examples exercise.
  std::set<int32> used;
  for (const auto &e : ex) {
    if (e.weights.cols() != ns)
      LK_ERR << "expression weights of " << e.key << " have " << e.weights.cols()
             << " columns, the model has " << ns << " shapes";
    for (int32 t = 0; t < e.weights.rows(); ++t)
      for (int32 k = 0; k < ns; ++k)
        if (e.weights(t, k) != 0) used.insert(k);
  }
  std::vector<RgbdUtterance> utts(ex.size());
  for (std::size_t u = 0; u < ex.size(); ++u) {
    ReadRgbdUtterance(ex[u].dir, ex[u].key, &utts[u]);
    if (utts[u].NumFrames() != ex[u].weights.rows())
      LK_ERR << "utterance " << ex[u].key << ": " << utts[u].NumFrames() << " frames but "
             << ex[u].weights.rows() << " rows of expression weights";
  }
  Vec3 scale = Vec3::Ones();
  const bool fit_scale = opts.fit_scale;
  TrackerOptions rigid = topts;
  rigid.bsc_iters = 0;  // weights are known: track the pose only
  for (int32 iter = 0; iter < opts.iterations; ++iter) {
    // Track poses with the current model and collect observations.
    std::vector<Row> rows;
    for (std::size_t u = 0; u < ex.size(); ++u) {
      const RgbdUtterance &utt = utts[u];
      FaceTracker tracker(*subject, utt.cam, rigid);
      RigidTransform pose;
      bool have_pose = false;
      int32 used_frames = 0;
      for (int32 t = 0; t < utt.NumFrames(); ++t) {
        if (!utt.has_depth[t]) continue;
        DepthImage depth;
        try {
          ReadPng16(utt.DepthPath(t), &depth);
        } catch (const Error &e) {
          LK_WARN << "utterance " << ex[u].key << " frame " << t << ": " << e.message();
          continue;
        }
        if (depth.width != utt.cam.width || depth.height != utt.cam.height) {
          LK_WARN << "utterance " << ex[u].key << " frame " << t << ": depth image is "
                  << depth.width << " x " << depth.height << ", expected " << utt.cam.width
                  << " x " << utt.cam.height;
          continue;
        }
        VectorF x = ex[u].weights.row(t).transpose();
        VectorF uv = utt.landmarks.row(t).transpose();
        if (!have_pose) {
          // First frame (or after a loss): initialise from the landmarks.
          FaceTracker init(*subject, utt.cam, rigid);
          FrameResult r0 = init.Track(&depth, &uv);
          if (r0.status == FrameStatus::kLost) continue;
          pose = r0.pose;
        }
        FrameResult r = tracker.TrackFrom(&depth, &uv, x, pose);
        if (r.status == FrameStatus::kLost) {
          LK_WARN << "utterance " << ex[u].key << " frame " << t << ": face lost";
          have_pose = false;
          continue;
        }
        pose = r.pose;
        have_pose = true;
        if (used_frames++ % opts.frame_stride != 0) continue;
        Observe(*subject, utt.cam, topts, pose, x, &depth, uv, &rows, static_cast<int32>(u));
      }
    }
    if (rows.empty()) LK_ERR << "no usable frames in the expression examples";
    // Stage 1: the neutral, from frames whose weights are all zero.
    // Unknowns: 3 coefficients per basis centre.  The displacement is
    // relative to the current subject, so each iteration refines it.
    // With `head`, 9 more unknowns that no ridge holds back: the head's
    // scale per axis about the model's origin (ds, relative) and a rigid
    // motion of the whole face (w, t; dv = w x v + t), as (*head)(0..8).
    auto solve_field = [&](const std::vector<const Row *> &sel, const std::function<double(int32)> &gain,
                           double ridge, MatrixF *field /* V x 3 */,
                           Eigen::Matrix<double, 9, 1> *head = nullptr) {
      const int32 nf = 3 * nc, nu = nf + (head ? 9 : 0);
      Eigen::MatrixXd a = Eigen::MatrixXd::Zero(nu, nu);
      Eigen::VectorXd b = Eigen::VectorXd::Zero(nu);
      std::vector<int32> idx;
      std::vector<double> val;
      for (const Row *row : sel) {
        double s = gain(row->vertex);
        if (s == 0) continue;
        idx.clear();
        val.clear();
        for (const auto &cp : basis.active[row->vertex])
          for (int d = 0; d < 3; ++d) {
            idx.push_back(3 * cp.first + d);
            val.push_back(s * cp.second * row->g(d));
          }
        if (head) {
          const int32 i = row->vertex;
          Vec3 v(subject->Neutral()(i, 0), subject->Neutral()(i, 1), subject->Neutral()(i, 2));
          Vec3 vg = v.cross(row->g);  // g . (w x v) = w . (v x g)
          for (int d = 0; d < 3; ++d) {
            idx.push_back(nf + d);
            val.push_back(fit_scale ? row->g(d) * v(d) : 0.0);
            idx.push_back(nf + 3 + d);
            val.push_back(vg(d));
            idx.push_back(nf + 6 + d);
            val.push_back(row->g(d));
          }
        }
        for (std::size_t p = 0; p < idx.size(); ++p) {
          b(idx[p]) += row->weight * row->r * val[p];
          for (std::size_t q = 0; q < idx.size(); ++q)
            if (idx[q] <= idx[p]) a(idx[p], idx[q]) += row->weight * val[p] * val[q];
        }
      }
      for (int32 i = 0; i < nf; ++i) a(i, i) += ridge;
      for (int32 i = nf; i < nu; ++i) a(i, i) += 1e-6 * a(i, i) + 1e-6;
      CholeskySolve(&a, &b);
      const Eigen::VectorXd &coef = b;
      if (head) *head = b.tail<9>();
      field->setZero(nv, 3);
      for (int32 i = 0; i < nv; ++i) {
        double s = gain(i);
        if (s == 0) continue;
        for (int32 c = 0; c < nc; ++c) {
          double p = basis.phi(i, c);
          if (p < 1e-6) continue;
          for (int d = 0; d < 3; ++d) (*field)(i, d) += static_cast<float>(s * p * coef(3 * c + d));
        }
      }
    };
    std::vector<const Row *> neutral_rows;
    for (const Row &row : rows)
      if (row.x.squaredNorm() == 0) neutral_rows.push_back(&row);
    if (!neutral_rows.empty()) {
      // The neutral: a smooth field, and with it the head's size and a
      // rigid motion.  Heads differ by some 5% per axis, up to 6 mm at the
      // rim of the face and the chin and smoothly across all of it; a
      // ridge-bound field alone followed only part of that, and the rest
      // went into the expression deltas and, when tracking, into the BSCs.
      // The rigid part is not the face's shape but the poses' (the data
      // fix a face only up to its pose), so it is not added to the model:
      // the model keeps its frame, and the poses take the motion.
      MatrixF d0;
      Eigen::Matrix<double, 9, 1> hd;
      solve_field(neutral_rows, [](int32) { return 1.0; }, opts.neutral_ridge, &d0, &hd);
      Vec3 ds = hd.head<3>(), w = hd.segment<3>(3), t = hd.tail<3>();
      for (int d = 0; d < 3; ++d) ds(d) = std::min(0.3, std::max(-0.3, ds(d)));
      // Rows were linearised at the old model: shift their targets by the
      // change of the vertex as its frame posed it.
      for (Row &row : rows) {
        const int32 i = row.vertex;
        Vec3 v(subject->Neutral()(i, 0), subject->Neutral()(i, 1), subject->Neutral()(i, 2));
        for (int32 k = 0; k < ns; ++k)
          if (row.x(k) != 0)
            for (int d = 0; d < 3; ++d) v(d) += row.x(k) * subject->Deltas()(3 * i + d, k);
        Vec3 dv = ds.cwiseProduct(v) + w.cross(v) + t + Vec3(d0(i, 0), d0(i, 1), d0(i, 2));
        row.r -= row.g.dot(dv);
      }
      for (int32 i = 0; i < nv; ++i)
        for (int d = 0; d < 3; ++d) {
          subject->Neutral()(i, d) =
              static_cast<float>(subject->Neutral()(i, d) * (1 + ds(d)) + d0(i, d));
          for (int32 k = 0; k < ns; ++k)
            subject->Deltas()(3 * i + d, k) *= static_cast<float>(1 + ds(d));
        }
      scale = scale.cwiseProduct(Vec3::Ones() + ds);
    } else {
      LK_WARN << "no neutral frames (all-zero weights) among the examples; the neutral "
                 "stays generic";
    }
    // Stage 2: each used shape from the frames that use it; the residual
    // of a row is g . (x_k dB_k), so the basis is scaled by x_k and by the
    // shape's support (where the generic delta moves the face).
    for (int32 k : used) {
      std::vector<const Row *> sel;
      for (const Row &row : rows)
        if (row.x(k) != 0) sel.push_back(&row);
      if (sel.empty()) continue;
      // All frames of a selection share x_k only for one-hot examples;
      // the gain is per row, so fold x_k into the row instead.
      std::vector<Row> scaled;
      scaled.reserve(sel.size());
      for (const Row *row : sel) {
        Row r2 = *row;
        r2.g *= row->x(k);
        scaled.push_back(r2);
      }
      std::vector<const Row *> ptrs;
      for (const Row &r2 : scaled) ptrs.push_back(&r2);
      const MatrixF &bd = generic.Deltas();
      auto support = [&](int32 i) {
        double m = std::max({std::fabs(bd(3 * i, k)), std::fabs(bd(3 * i + 1, k)),
                             std::fabs(bd(3 * i + 2, k))});
        return std::min(1.0, m / 1.0);
      };
      MatrixF dk;
      solve_field(ptrs, support, opts.delta_ridge, &dk);
      for (int32 i = 0; i < nv; ++i)
        for (int d = 0; d < 3; ++d) subject->Deltas()(3 * i + d, k) += dk(i, d);
    }
    LK_LOG << "personalisation iteration " << iter + 1 << ": " << rows.size()
           << " observations, " << neutral_rows.size() << " of the neutral, " << used.size()
           << " shapes adapted; head scale " << scale.transpose();
  }
  subject->Check();
}

void ModelDistance(const BlendshapeModel &a, const BlendshapeModel &b,
                   const std::vector<int32> &shapes, bool rigid_align, double *neutral_rms,
                   double *delta_rms) {
  if (a.NumVertices() != b.NumVertices() || a.NumShapes() != b.NumShapes())
    LK_ERR << "models differ in size: " << a.NumVertices() << " vs " << b.NumVertices()
           << " vertices, " << a.NumShapes() << " vs " << b.NumShapes() << " shapes";
  const int32 nv = a.NumVertices();
  // Fixed-size arithmetic only: GCC 12 warns spuriously on Eigen's
  // AVX-512 reductions over dynamic matrices.
  std::vector<Vec3> pa(nv), pb(nv);
  Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
  for (int32 i = 0; i < nv; ++i) {
    pa[i] = Vec3(a.Neutral()(i, 0), a.Neutral()(i, 1), a.Neutral()(i, 2));
    pb[i] = Vec3(b.Neutral()(i, 0), b.Neutral()(i, 1), b.Neutral()(i, 2));
    ca += pa[i] / nv;
    cb += pb[i] / nv;
  }
  Mat3 rot = Mat3::Identity();
  if (rigid_align) {
    // Kabsch: the rotation and translation taking a's neutral nearest b's.
    Mat3 h = Mat3::Zero();
    for (int32 i = 0; i < nv; ++i) h += (pa[i] - ca) * (pb[i] - cb).transpose();
    Eigen::JacobiSVD<Mat3> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 d = Mat3::Identity();
    if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) d(2, 2) = -1;
    rot = svd.matrixV() * d * svd.matrixU().transpose();
    for (int32 i = 0; i < nv; ++i) pa[i] = rot * (pa[i] - ca) + cb;
  }
  double sn = 0;
  for (int32 i = 0; i < nv; ++i) sn += (pa[i] - pb[i]).squaredNorm();
  *neutral_rms = std::sqrt(sn / nv);
  std::vector<int32> ks = shapes;
  if (ks.empty())
    for (int32 k = 0; k < a.NumShapes(); ++k) ks.push_back(k);
  double s = 0;
  for (int32 k : ks)
    for (int32 i = 0; i < nv; ++i) {
      Vec3 da(a.Deltas()(3 * i, k), a.Deltas()(3 * i + 1, k), a.Deltas()(3 * i + 2, k));
      Vec3 db(b.Deltas()(3 * i, k), b.Deltas()(3 * i + 1, k), b.Deltas()(3 * i + 2, k));
      s += (rot * da - db).squaredNorm();
    }
  *delta_rms = std::sqrt(s / (ks.size() * nv));
}

}  // namespace lipkit
