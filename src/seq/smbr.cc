// seq/smbr.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "seq/smbr.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/log.h"

namespace lipkit {

bool ComputeSmbr(const DenGraph &graph, const MatrixF &loglikes,
                 const std::vector<int32> &ref, double acoustic_scale,
                 SmbrResult *result, MatrixF *grad, MatrixD *gamma_out,
                 MatrixD *c_out) {
  const int32 T = loglikes.rows(), N = graph.NumNodes(), P = graph.num_pdfs;
  LK_ASSERT(loglikes.cols() == P && static_cast<int32>(ref.size()) == T);
  *result = SmbrResult();
  if (T == 0 || N == 0 || !loglikes.allFinite()) return false;
  for (int32 t = 0; t < T; t++) {
    LK_ASSERT(ref[t] < P);
    if (ref[t] >= 0) result->num_scored += 1.0;
  }
  std::vector<char> used(P, 0);
  for (int32 p : graph.node_pdf) used[p] = 1;

  // Emission factors exp(scale * (loglike - max over the graph's pdfs)):
  // the per-frame offset cancels in every ratio and is added back to the
  // log-probability only.
  std::vector<double> emit(static_cast<size_t>(T) * P);
  double offset_sum = 0.0;
  for (int32 t = 0; t < T; t++) {
    const float *row = loglikes.data() + static_cast<size_t>(t) * P;
    double m = -std::numeric_limits<double>::infinity();
    for (int32 p = 0; p < P; p++)
      if (used[p]) m = std::max(m, static_cast<double>(row[p]));
    offset_sum += acoustic_scale * m;
    double *e = emit.data() + static_cast<size_t>(t) * P;
    for (int32 p = 0; p < P; p++)
      e[p] = used[p] ? std::exp(acoustic_scale * (row[p] - m)) : 0.0;
  }
  auto b = [&](int32 t, int32 j) {
    return emit[static_cast<size_t>(t) * P + graph.node_pdf[j]];
  };
  auto acc = [&](int32 t, int32 j) {
    return ref[t] >= 0 && graph.node_pdf[j] == ref[t] ? 1.0 : 0.0;
  };

  // Forward: alpha and alphaA = alpha * alpha' (partial accuracy up to and
  // including t), both divided by the frame's scale s_t = sum_j alpha.  The
  // two are interleaved (fwd[2j], fwd[2j+1]) so that each arc reads one
  // index and touches one cache line.
  std::vector<double> fwd(static_cast<size_t>(T) * N * 2), scale(T);
  double log_scale_sum = 0.0;
  for (int32 t = 0; t < T; t++) {
    double *a = fwd.data() + static_cast<size_t>(t) * N * 2;
    if (t == 0) {
      for (int32 j = 0; j < N; j++) {
        a[2 * j] = graph.initial[j];
        a[2 * j + 1] = 0.0;
      }
    } else {
      std::fill(a, a + 2 * N, 0.0);
      const double *ap = a - 2 * N;
      for (int32 i = 0; i < N; i++) {
        const double x = ap[2 * i], xa = ap[2 * i + 1];
        if (x == 0.0 && xa == 0.0) continue;
        for (int32 k = graph.arc_begin[i]; k < graph.arc_begin[i + 1]; k++) {
          double *d = a + 2 * graph.arc_dest[k];
          const double w = graph.arc_prob[k];
          d[0] += x * w;
          d[1] += xa * w;
        }
      }
    }
    double s = 0.0;
    for (int32 j = 0; j < N; j++) {
      const double bj = b(t, j);
      a[2 * j] *= bj;
      a[2 * j + 1] = a[2 * j + 1] * bj + a[2 * j] * acc(t, j);
      s += a[2 * j];
    }
    if (!(s > 0) || !std::isfinite(s)) return false;
    const double inv = 1.0 / s;
    for (int32 j = 0; j < 2 * N; j++) a[j] *= inv;
    scale[t] = s;
    log_scale_sum += std::log(s);
  }
  const double *a_last = fwd.data() + static_cast<size_t>(T - 1) * N * 2;
  double z = 0.0, z_acc = 0.0;
  for (int32 j = 0; j < N; j++) {
    z += a_last[2 * j] * graph.final_prob[j];
    z_acc += a_last[2 * j + 1] * graph.final_prob[j];
  }
  if (!(z > 0) || !std::isfinite(z)) return false;
  const double c_avg = z_acc / z;
  result->objective = c_avg;
  result->log_prob = log_scale_sum + std::log(z) + offset_sum;
  // The objective needs the forward pass only.
  if (!grad && !gamma_out && !c_out) return true;

  // Backward: beta and betaA = beta * beta' (accuracy of frames after t),
  // scaled by the same s_{t+1} and interleaved likewise; the derivative is
  // gathered frame by frame.
  if (grad) grad->setZero(T, P);
  if (gamma_out) gamma_out->setZero(T, N);
  if (c_out) c_out->setZero(T, N);
  std::vector<double> bwd(2 * N, 0.0), u(2 * N);
  for (int32 j = 0; j < N; j++) bwd[2 * j] = graph.final_prob[j];
  const double inv_z = 1.0 / z;
  for (int32 t = T - 1; t >= 0; t--) {
    if (t < T - 1) {
      const double inv = 1.0 / scale[t + 1];
      for (int32 j = 0; j < N; j++) {
        const double w = b(t + 1, j) * inv;
        u[2 * j] = w * bwd[2 * j];
        u[2 * j + 1] = w * (bwd[2 * j + 1] + acc(t + 1, j) * bwd[2 * j]);
      }
      for (int32 i = 0; i < N; i++) {
        double s = 0.0, sa = 0.0;
        for (int32 k = graph.arc_begin[i]; k < graph.arc_begin[i + 1]; k++) {
          const double *d = u.data() + 2 * graph.arc_dest[k];
          const double w = graph.arc_prob[k];
          s += w * d[0];
          sa += w * d[1];
        }
        bwd[2 * i] = s;
        bwd[2 * i + 1] = sa;
      }
    }
    const double *a = fwd.data() + static_cast<size_t>(t) * N * 2;
    float *g = grad ? grad->data() + static_cast<size_t>(t) * P : nullptr;
    for (int32 j = 0; j < N; j++) {
      const double gamma = a[2 * j] * bwd[2 * j] * inv_z;
      if (gamma == 0.0) continue;
      // gamma * c = (alphaA beta + alpha betaA) / Z: no division by alpha.
      const double gamma_c =
          (a[2 * j + 1] * bwd[2 * j] + a[2 * j] * bwd[2 * j + 1]) * inv_z;
      if (g) g[graph.node_pdf[j]] += acoustic_scale * (gamma_c - c_avg * gamma);
      if (gamma_out) (*gamma_out)(t, j) = gamma;
      if (c_out) (*c_out)(t, j) = gamma_c / gamma;
    }
  }
  return true;
}

}  // namespace lipkit
