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
  // including t), both divided by the frame's scale s_t = sum_j alpha.
  std::vector<double> alpha(static_cast<size_t>(T) * N),
      alpha_acc(static_cast<size_t>(T) * N), scale(T);
  double log_scale_sum = 0.0;
  for (int32 t = 0; t < T; t++) {
    double *a = alpha.data() + static_cast<size_t>(t) * N;
    double *aa = alpha_acc.data() + static_cast<size_t>(t) * N;
    if (t == 0) {
      for (int32 j = 0; j < N; j++) {
        a[j] = graph.initial[j];
        aa[j] = 0.0;
      }
    } else {
      std::fill(a, a + N, 0.0);
      std::fill(aa, aa + N, 0.0);
      const double *ap = a - N, *aap = aa - N;
      for (int32 i = 0; i < N; i++) {
        const double x = ap[i], xa = aap[i];
        if (x == 0.0 && xa == 0.0) continue;
        for (int32 k = graph.arc_begin[i]; k < graph.arc_begin[i + 1]; k++) {
          const int32 d = graph.arc_dest[k];
          const double w = graph.arc_prob[k];
          a[d] += x * w;
          aa[d] += xa * w;
        }
      }
    }
    double s = 0.0;
    for (int32 j = 0; j < N; j++) {
      a[j] *= b(t, j);
      aa[j] = aa[j] * b(t, j) + a[j] * acc(t, j);
      s += a[j];
    }
    if (!(s > 0) || !std::isfinite(s)) return false;
    const double inv = 1.0 / s;
    for (int32 j = 0; j < N; j++) {
      a[j] *= inv;
      aa[j] *= inv;
    }
    scale[t] = s;
    log_scale_sum += std::log(s);
  }
  const double *a_last = alpha.data() + static_cast<size_t>(T - 1) * N;
  const double *aa_last = alpha_acc.data() + static_cast<size_t>(T - 1) * N;
  double z = 0.0, z_acc = 0.0;
  for (int32 j = 0; j < N; j++) {
    z += a_last[j] * graph.final_prob[j];
    z_acc += aa_last[j] * graph.final_prob[j];
  }
  if (!(z > 0) || !std::isfinite(z)) return false;
  const double c_avg = z_acc / z;
  result->objective = c_avg;
  result->log_prob = log_scale_sum + std::log(z) + offset_sum;

  // Backward: beta and betaA = beta * beta' (accuracy of frames after t),
  // scaled by the same s_{t+1}; the derivative is gathered frame by frame.
  if (grad) grad->setZero(T, P);
  if (gamma_out) gamma_out->setZero(T, N);
  if (c_out) c_out->setZero(T, N);
  std::vector<double> beta(graph.final_prob), beta_acc(N, 0.0), u(N), ua(N);
  const double inv_z = 1.0 / z;
  for (int32 t = T - 1; t >= 0; t--) {
    if (t < T - 1) {
      const double inv = 1.0 / scale[t + 1];
      for (int32 j = 0; j < N; j++) {
        const double w = b(t + 1, j) * inv;
        u[j] = w * beta[j];
        ua[j] = w * (beta_acc[j] + acc(t + 1, j) * beta[j]);
      }
      for (int32 i = 0; i < N; i++) {
        double s = 0.0, sa = 0.0;
        for (int32 k = graph.arc_begin[i]; k < graph.arc_begin[i + 1]; k++) {
          const int32 d = graph.arc_dest[k];
          const double w = graph.arc_prob[k];
          s += w * u[d];
          sa += w * ua[d];
        }
        beta[i] = s;
        beta_acc[i] = sa;
      }
    }
    const double *a = alpha.data() + static_cast<size_t>(t) * N;
    const double *aa = alpha_acc.data() + static_cast<size_t>(t) * N;
    float *g = grad ? grad->data() + static_cast<size_t>(t) * P : nullptr;
    for (int32 j = 0; j < N; j++) {
      const double gamma = a[j] * beta[j] * inv_z;
      if (gamma == 0.0) continue;
      // gamma * c = (alphaA beta + alpha betaA) / Z: no division by alpha.
      const double gamma_c = (aa[j] * beta[j] + a[j] * beta_acc[j]) * inv_z;
      if (g) g[graph.node_pdf[j]] += acoustic_scale * (gamma_c - c_avg * gamma);
      if (gamma_out) (*gamma_out)(t, j) = gamma;
      if (c_out) (*c_out)(t, j) = gamma_c / gamma;
    }
  }
  return true;
}

}  // namespace lipkit
