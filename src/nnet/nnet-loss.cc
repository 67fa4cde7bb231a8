// nnet/nnet-loss.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics
// when Eigen's packet code is inlined (a compiler false positive).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nnet/nnet-loss.h"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "base/log.h"
#include "nnet/nnet-parallel.h"
#include "util/io-funcs.h"

namespace lipkit {

void PosteriorHolder::Write(std::ostream &os, bool binary, const T &t) {
  InitKaldiOutputStream(os, binary);
  if (binary) {
    WriteBasicType(os, true, static_cast<int32>(t.size()));
    for (const auto &frame : t) {
      WriteBasicType(os, true, static_cast<int32>(frame.size()));
      for (const auto &p : frame) {
        WriteBasicType(os, true, p.first);
        WriteBasicType(os, true, p.second);
      }
    }
  } else {
    for (const auto &frame : t) {
      os << "[ ";
      for (const auto &p : frame) os << p.first << ' ' << p.second << ' ';
      os << "] ";
    }
    os << '\n';
  }
}

void PosteriorHolder::Read(std::istream &is) {
  bool binary;
  InitKaldiInputStream(is, &binary);
  t_.clear();
  if (binary) {
    int32 n;
    ReadBasicType(is, true, &n);
    if (n < 0) LK_ERR << "Reading posterior: impossible frame count " << n;
    t_.resize(n);
    for (int32 i = 0; i < n; i++) {
      int32 m;
      ReadBasicType(is, true, &m);
      if (m < 0) LK_ERR << "Reading posterior: impossible count " << m
                        << " at frame " << i;
      t_[i].resize(m);
      for (int32 j = 0; j < m; j++) {
        ReadBasicType(is, true, &t_[i][j].first);
        ReadBasicType(is, true, &t_[i][j].second);
      }
    }
    return;
  }
  std::string line = internal::ReadRestOfLine(is);
  std::istringstream ls(line);
  std::string tok;
  while (ls >> tok) {
    if (tok != "[")
      LK_ERR << "Reading posterior in text mode: expected '[', got '" << tok
             << "'";
    t_.emplace_back();
    while (true) {
      if (!(ls >> tok))
        LK_ERR << "Reading posterior in text mode: missing ']'";
      if (tok == "]") break;
      char *end = nullptr;
      long id = std::strtol(tok.c_str(), &end, 10);
      std::string wtok;
      if (*end != '\0' || !(ls >> wtok))
        LK_ERR << "Reading posterior in text mode: bad pair at '" << tok << "'";
      double w = std::strtod(wtok.c_str(), &end);
      if (*end != '\0')
        LK_ERR << "Reading posterior in text mode: bad weight '" << wtok << "'";
      t_.back().emplace_back(static_cast<int32>(id), static_cast<BaseFloat>(w));
    }
  }
}

void AlignmentToPosterior(const std::vector<int32> &ali, Posterior *post) {
  post->resize(ali.size());
  for (size_t t = 0; t < ali.size(); t++) {
    (*post)[t].clear();
    (*post)[t].emplace_back(ali[t], 1.0f);
  }
}

template <typename Real>
void ComputeXent(const Matrix<Real> &output, bool log_output,
                 const FrameTargets &targets, XentStats *stats,
                 Matrix<Real> *diff) {
  const int32 n = output.rows(), dim = output.cols(), width = targets.ids.cols();
  LK_ASSERT(targets.ids.rows() == n && targets.weights.rows() == n &&
            targets.weights.cols() == width);
  if (diff) diff->resize(n, dim);
  // Floor for log(0): a posterior can underflow to 0 in float.
  const double kFloor = 1e-20;
  // Rows in parallel, each row's figures kept apart and summed in row order
  // below, so the totals do not depend on the number of threads.
  std::vector<double> row_loss(n), row_weight(n);
  std::vector<char> row_correct(n);
  ParallelRows(n, dim, [&](int64 r0, int64 r1) {
    for (int64 r = r0; r < r1; r++) {
      double loss = 0.0, wsum = 0.0, best_w = -1.0;
      int32 best_t = -1;
      for (int32 k = 0; k < width; k++) {
        int32 id = targets.ids(r, k);
        if (id < 0) continue;
        if (id >= dim)
          LK_ERR << "Target class " << id << " is outside the network's "
                 << dim << " outputs";
        double w = targets.weights(r, k);
        double logy = log_output ? static_cast<double>(output(r, id))
                                 : std::log(std::max<double>(output(r, id),
                                                             kFloor));
        loss -= w * logy;
        wsum += w;
        if (w > best_w) {
          best_w = w;
          best_t = id;
        }
      }
      Eigen::Index best_y;
      output.row(r).maxCoeff(&best_y);
      row_correct[r] = best_t >= 0 && best_y == best_t;
      row_loss[r] = loss;
      row_weight[r] = wsum;
      if (diff) {
        if (log_output) diff->row(r) = output.row(r).array().exp().matrix();
        else diff->row(r) = output.row(r);
        if (wsum != 1.0) diff->row(r) *= static_cast<Real>(wsum);
        for (int32 k = 0; k < width; k++) {
          int32 id = targets.ids(r, k);
          if (id >= 0) (*diff)(r, id) -= targets.weights(r, k);
        }
      }
    }
  });
  for (int32 r = 0; r < n; r++) {
    stats->loss += row_loss[r];
    stats->frames += row_weight[r];
    if (row_correct[r]) stats->correct += 1.0;
  }
  stats->num_frames += n;
}

template void ComputeXent<float>(const MatrixF &, bool, const FrameTargets &,
                                 XentStats *, MatrixF *);
template void ComputeXent<double>(const MatrixD &, bool, const FrameTargets &,
                                  XentStats *, MatrixD *);

}  // namespace lipkit
