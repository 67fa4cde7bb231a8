// hmm/hmm-align.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "hmm/hmm-align.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "base/log.h"

namespace lipkit {

namespace {
const double kNegInf = -std::numeric_limits<double>::infinity();

double LogAdd(double a, double b) {
  if (a < b) std::swap(a, b);
  if (b == kNegInf) return a;
  return a + std::log1p(std::exp(b - a));
}

void CheckLoglikes(const AlignGraph &graph, const MatrixF &loglikes) {
  if (loglikes.cols() != static_cast<Eigen::Index>(graph.pdfs.size()))
    LK_ERR << "Alignment: likelihood matrix has " << loglikes.cols()
           << " columns, the graph uses " << graph.pdfs.size() << " pdfs";
}
}  // namespace

void AlignConfig::Register(OptionsItf *opts) {
  opts->Register("beam", &beam, "Decoding beam used in alignment");
  opts->Register("retry-beam", &retry_beam,
                 "Decoding beam for a second try at alignment (0: no retry)");
}

void AlignConfig::Validate() const {
  if (!(beam > 0.0f)) LK_ERR << "--beam must be positive, got " << beam;
  if (retry_beam != 0.0f && retry_beam <= beam)
    LK_ERR << "--retry-beam must be 0 or larger than --beam (" << beam
           << "), got " << retry_beam;
}

bool ViterbiAlign(const AlignGraph &graph, const MatrixF &loglikes,
                  float acoustic_scale, float beam,
                  std::vector<int32> *alignment, double *score) {
  CheckLoglikes(graph, loglikes);
  alignment->clear();
  const int32 T = static_cast<int32>(loglikes.rows());
  const int32 N = graph.NumNodes();
  if (T == 0 || N == 0) return false;
  // Flatten the arcs so that one int32 per (frame, node) identifies the
  // arc by which the node was entered.
  std::vector<int32> arc_offset(N + 1, 0);
  for (int32 n = 0; n < N; ++n)
    arc_offset[n + 1] = arc_offset[n] + static_cast<int32>(graph.arcs[n].size());
  std::vector<int32> arc_src(arc_offset[N]);
  for (int32 n = 0; n < N; ++n)
    for (int32 k = arc_offset[n]; k < arc_offset[n + 1]; ++k) arc_src[k] = n;

  std::vector<double> cur(N, kNegInf), next(N, kNegInf);
  // back[t * N + n]: flat arc index into n at frame t (-1 at t = 0).
  std::vector<int32> back(static_cast<size_t>(T) * N, -1);
  for (const auto &s : graph.start)
    cur[s.first] = std::max(cur[s.first], static_cast<double>(s.second));
  for (int32 t = 0; t < T; ++t) {
    double best = kNegInf;
    for (int32 n = 0; n < N; ++n)
      if (cur[n] != kNegInf) {
        cur[n] += acoustic_scale * loglikes(t, graph.node_col[n]);
        best = std::max(best, cur[n]);
      }
    if (best == kNegInf) return false;
    const double cutoff = best - beam;
    if (t + 1 == T) break;
    std::fill(next.begin(), next.end(), kNegInf);
    int32 *bp = &back[static_cast<size_t>(t + 1) * N];
    for (int32 n = 0; n < N; ++n) {
      if (cur[n] < cutoff) continue;  // pruned (or inactive)
      const auto &arcs = graph.arcs[n];
      for (size_t k = 0; k < arcs.size(); ++k) {
        const AlignGraph::Arc &a = arcs[k];
        if (a.dest == AlignGraph::kFinal) continue;
        double s = cur[n] + a.weight;
        if (s > next[a.dest]) {
          next[a.dest] = s;
          bp[a.dest] = arc_offset[n] + static_cast<int32>(k);
        }
      }
    }
    cur.swap(next);
  }
  // Best final arc at the last frame.
  double best = kNegInf;
  int32 best_arc = -1;
  double best_last = kNegInf;
  for (int32 n = 0; n < N; ++n) best_last = std::max(best_last, cur[n]);
  for (int32 n = 0; n < N; ++n) {
    if (cur[n] == kNegInf || cur[n] < best_last - beam) continue;
    const auto &arcs = graph.arcs[n];
    for (size_t k = 0; k < arcs.size(); ++k)
      if (arcs[k].dest == AlignGraph::kFinal && cur[n] + arcs[k].weight > best) {
        best = cur[n] + arcs[k].weight;
        best_arc = arc_offset[n] + static_cast<int32>(k);
      }
  }
  if (best_arc < 0) return false;
  alignment->resize(T);
  int32 arc = best_arc;
  for (int32 t = T - 1; t >= 0; --t) {
    int32 n = arc_src[arc];
    (*alignment)[t] = graph.arcs[n][arc - arc_offset[n]].tid;
    if (t > 0) {
      arc = back[static_cast<size_t>(t) * N + n];
      LK_ASSERT(arc >= 0);
    }
  }
  *score = best;
  return true;
}

bool AlignWithRetry(const AlignGraph &graph, const MatrixF &loglikes,
                    float acoustic_scale, const AlignConfig &config,
                    std::vector<int32> *alignment, double *score,
                    bool *retried) {
  *retried = false;
  if (ViterbiAlign(graph, loglikes, acoustic_scale, config.beam, alignment,
                   score))
    return true;
  if (config.retry_beam > config.beam) {
    *retried = true;
    return ViterbiAlign(graph, loglikes, acoustic_scale, config.retry_beam,
                        alignment, score);
  }
  return false;
}

double ForwardBackward(const AlignGraph &graph, const MatrixF &loglikes,
                       float acoustic_scale, Posterior *post) {
  CheckLoglikes(graph, loglikes);
  post->clear();
  const int32 T = static_cast<int32>(loglikes.rows());
  const int32 N = graph.NumNodes();
  if (T == 0 || N == 0) return kNegInf;
  // alpha(t, n): log-score of frames 0..t ending in node n (emission of t
  // included); beta(t, n): log-score of leaving n after frame t and
  // emitting frames t+1..T-1 to the end.
  MatrixD alpha = MatrixD::Constant(T, N, kNegInf);
  MatrixD beta = MatrixD::Constant(T, N, kNegInf);
  for (const auto &s : graph.start)
    alpha(0, s.first) = LogAdd(alpha(0, s.first), s.second);
  for (int32 t = 0; t < T; ++t) {
    for (int32 n = 0; n < N; ++n)
      if (alpha(t, n) != kNegInf)
        alpha(t, n) += acoustic_scale * loglikes(t, graph.node_col[n]);
    if (t + 1 == T) break;
    for (int32 n = 0; n < N; ++n) {
      if (alpha(t, n) == kNegInf) continue;
      for (const AlignGraph::Arc &a : graph.arcs[n])
        if (a.dest != AlignGraph::kFinal)
          alpha(t + 1, a.dest) = LogAdd(alpha(t + 1, a.dest), alpha(t, n) + a.weight);
    }
  }
  for (int32 n = 0; n < N; ++n)
    for (const AlignGraph::Arc &a : graph.arcs[n])
      if (a.dest == AlignGraph::kFinal)
        beta(T - 1, n) = LogAdd(beta(T - 1, n), a.weight);
  for (int32 t = T - 2; t >= 0; --t)
    for (int32 n = 0; n < N; ++n)
      for (const AlignGraph::Arc &a : graph.arcs[n])
        if (a.dest != AlignGraph::kFinal)
          beta(t, n) = LogAdd(
              beta(t, n), a.weight +
                              acoustic_scale * loglikes(t + 1, graph.node_col[a.dest]) +
                              beta(t + 1, a.dest));
  double total = kNegInf;
  for (int32 n = 0; n < N; ++n) total = LogAdd(total, alpha(T - 1, n) + beta(T - 1, n));
  if (total == kNegInf) return kNegInf;
  post->resize(T);
  for (int32 t = 0; t < T; ++t) {
    std::map<int32, double> by_tid;
    for (int32 n = 0; n < N; ++n) {
      if (alpha(t, n) == kNegInf) continue;
      for (const AlignGraph::Arc &a : graph.arcs[n]) {
        double s;
        if (a.dest == AlignGraph::kFinal) {
          if (t + 1 != T) continue;
          s = alpha(t, n) + a.weight;
        } else {
          if (t + 1 == T) continue;
          s = alpha(t, n) + a.weight +
              acoustic_scale * loglikes(t + 1, graph.node_col[a.dest]) +
              beta(t + 1, a.dest);
        }
        if (s == kNegInf) continue;
        by_tid[a.tid] += std::exp(s - total);
      }
    }
    for (const auto &p : by_tid)
      if (p.second > 0.0) (*post)[t].emplace_back(p.first, static_cast<float>(p.second));
  }
  return total;
}

}  // namespace lipkit
