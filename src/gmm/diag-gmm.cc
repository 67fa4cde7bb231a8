// gmm/diag-gmm.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).

// GCC 12 with AVX-512 reports false -Wmaybe-uninitialized inside Eigen's
// vectorised reductions (sum, maxCoeff) of float data.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include "gmm/diag-gmm.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "base/log.h"
#include "matrix/kaldi-matrix.h"
#include "util/io-funcs.h"

namespace lipkit {

void DiagGmm::Resize(int32 num_gauss, int32 dim) {
  LK_ASSERT(num_gauss > 0 && dim > 0);
  gconsts_.setZero(num_gauss);
  weights_.setConstant(num_gauss, 1.0f / num_gauss);
  means_invvars_.setZero(num_gauss, dim);
  inv_vars_.setOnes(num_gauss, dim);
  ComputeGconsts();
}

void DiagGmm::SetParams(const VectorD &weights, const MatrixD &means,
                        const MatrixD &vars) {
  LK_ASSERT(weights.size() == means.rows() && means.rows() == vars.rows() &&
            means.cols() == vars.cols() && means.rows() > 0);
  if (!(vars.minCoeff() > 0.0))
    LK_ERR << "DiagGmm: variances must be positive (min " << vars.minCoeff()
           << ")";
  weights_ = weights.cast<float>();
  MatrixD inv = vars.cwiseInverse();
  inv_vars_ = inv.cast<float>();
  means_invvars_ = means.cwiseProduct(inv).cast<float>();
  ComputeGconsts();
}

void DiagGmm::GetMeans(MatrixD *means) const {
  *means = means_invvars_.cast<double>().cwiseQuotient(inv_vars_.cast<double>());
}

void DiagGmm::GetVars(MatrixD *vars) const {
  *vars = inv_vars_.cast<double>().cwiseInverse();
}

void DiagGmm::ComputeGconsts() {
  const int32 n = NumGauss(), d = Dim();
  const double log2pi = std::log(2.0 * M_PI);
  gconsts_.resize(n);
  for (int32 m = 0; m < n; ++m) {
    double g = std::log(static_cast<double>(weights_[m])) - 0.5 * d * log2pi;
    for (int32 i = 0; i < d; ++i) {
      double iv = inv_vars_(m, i);
      double mean = means_invvars_(m, i) / iv;
      g += 0.5 * std::log(iv) - 0.5 * mean * mean * iv;
    }
    // A zero weight gives -inf, which is what the component contributes;
    // NaN would poison the log-sum, so it is reported instead.
    if (std::isnan(g)) LK_ERR << "DiagGmm: NaN gconst for component " << m;
    gconsts_[m] = static_cast<float>(g);
  }
}

void DiagGmm::LogLikelihoods(const MatrixF &feats, MatrixF *loglikes) const {
  if (feats.cols() != Dim())
    LK_ERR << "DiagGmm: features have dimension " << feats.cols()
           << ", the model " << Dim();
  // [x, x^2] * [means_invvars; -0.5 inv_vars]^T: one product per block.
  loglikes->noalias() = feats * means_invvars_.transpose();
  loglikes->noalias() -= 0.5f * (feats.array().square().matrix() * inv_vars_.transpose());
  loglikes->rowwise() += gconsts_.transpose();
}

void LogSumExpRows(const MatrixF &m, VectorF *out) {
  out->resize(m.rows());
  for (Eigen::Index t = 0; t < m.rows(); ++t) {
    float mx = m.row(t).maxCoeff();
    if (!std::isfinite(mx)) {
      (*out)[t] = mx;
      continue;
    }
    (*out)[t] = mx + std::log((m.row(t).array() - mx).exp().sum());
  }
}

void DiagGmm::LogLikelihood(const MatrixF &feats, VectorF *loglikes) const {
  MatrixF ll;
  LogLikelihoods(feats, &ll);
  LogSumExpRows(ll, loglikes);
}

void DiagGmm::ComponentPosteriors(const MatrixF &feats, VectorF *loglikes,
                                  MatrixF *posteriors) const {
  LogLikelihoods(feats, posteriors);
  LogSumExpRows(*posteriors, loglikes);
  for (Eigen::Index t = 0; t < posteriors->rows(); ++t)
    posteriors->row(t) = (posteriors->row(t).array() - (*loglikes)[t]).exp();
}

void DiagGmm::Split(int32 target, float perturb_factor, std::mt19937 *rng) {
  if (target <= NumGauss()) return;
  MatrixD means, vars;
  GetMeans(&means);
  GetVars(&vars);
  VectorD w = weights_.cast<double>();
  const int32 d = Dim();
  int32 n = NumGauss();
  means.conservativeResize(target, d);
  vars.conservativeResize(target, d);
  w.conservativeResize(target);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (; n < target; ++n) {
    Eigen::Index m;
    w.head(n).maxCoeff(&m);
    w[m] *= 0.5;
    w[n] = w[m];
    vars.row(n) = vars.row(m);
    for (int32 i = 0; i < d; ++i) {
      double delta = perturb_factor * std::sqrt(vars(m, i)) * gauss(*rng);
      means(n, i) = means(m, i) + delta;
      means(m, i) -= delta;
    }
  }
  SetParams(w, means, vars);
}

void DiagGmm::Merge(int32 target) {
  if (target < 1) LK_ERR << "DiagGmm::Merge: target " << target << " < 1";
  if (target >= NumGauss()) return;
  MatrixD means, vars;
  GetMeans(&means);
  GetVars(&vars);
  VectorD w = weights_.cast<double>();
  const int32 d = Dim();
  std::vector<bool> alive(NumGauss(), true);
  VectorD logdet(NumGauss());
  for (int32 m = 0; m < NumGauss(); ++m) logdet[m] = vars.row(m).array().log().sum();
  // The merge of i and j, and its likelihood loss.
  auto merged = [&](int32 i, int32 j, Eigen::RowVectorXd *mean,
                    Eigen::RowVectorXd *var) {
    double wi = w[i], wj = w[j], ws = wi + wj;
    *mean = (wi * means.row(i) + wj * means.row(j)) / ws;
    Eigen::RowVectorXd second =
        (wi * (vars.row(i) + means.row(i).cwiseAbs2()) +
         wj * (vars.row(j) + means.row(j).cwiseAbs2())) / ws;
    *var = (second - mean->cwiseAbs2()).cwiseMax(1.0e-10);
    return 0.5 * (ws * var->array().log().sum() - wi * logdet[i] - wj * logdet[j]);
  };
  Eigen::RowVectorXd mean(d), var(d);
  for (int32 n = NumGauss(); n > target; --n) {
    double best = std::numeric_limits<double>::infinity();
    int32 bi = -1, bj = -1;
    for (int32 i = 0; i < NumGauss(); ++i) {
      if (!alive[i]) continue;
      for (int32 j = i + 1; j < NumGauss(); ++j) {
        if (!alive[j]) continue;
        double loss = merged(i, j, &mean, &var);
        if (loss < best) {
          best = loss;
          bi = i;
          bj = j;
        }
      }
    }
    merged(bi, bj, &mean, &var);
    means.row(bi) = mean;
    vars.row(bi) = var;
    w[bi] += w[bj];
    logdet[bi] = var.array().log().sum();
    alive[bj] = false;
  }
  VectorD nw(target);
  MatrixD nm(target, d), nv(target, d);
  int32 k = 0;
  for (int32 m = 0; m < NumGauss(); ++m)
    if (alive[m]) {
      nw[k] = w[m];
      nm.row(k) = means.row(m);
      nv.row(k) = vars.row(m);
      ++k;
    }
  SetParams(nw, nm, nv);
}

void DiagGmm::RemoveComponent(int32 m) {
  LK_ASSERT(m >= 0 && m < NumGauss() && NumGauss() > 1);
  MatrixD means, vars;
  GetMeans(&means);
  GetVars(&vars);
  VectorD w = weights_.cast<double>();
  const int32 n = NumGauss();
  for (int32 k = m; k + 1 < n; ++k) {
    means.row(k) = means.row(k + 1);
    vars.row(k) = vars.row(k + 1);
    w[k] = w[k + 1];
  }
  means.conservativeResize(n - 1, Dim());
  vars.conservativeResize(n - 1, Dim());
  w.conservativeResize(n - 1);
  w /= w.sum();
  SetParams(w, means, vars);
}

void DiagGmm::Write(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "<DiagGMM>");
  if (!binary) os << "\n";
  WriteToken(os, binary, "<GCONSTS>");
  WriteKaldiVector(os, binary, gconsts_);
  WriteToken(os, binary, "<WEIGHTS>");
  WriteKaldiVector(os, binary, weights_);
  WriteToken(os, binary, "<MEANS_INVVARS>");
  WriteKaldiMatrix(os, binary, means_invvars_);
  WriteToken(os, binary, "<INV_VARS>");
  WriteKaldiMatrix(os, binary, inv_vars_);
  WriteToken(os, binary, "</DiagGMM>");
  if (!binary) os << "\n";
}

void DiagGmm::Read(std::istream &is, bool binary) {
  std::string token;
  ReadToken(is, binary, &token);
  if (token != "<DiagGMM>" && token != "<DiagGMMBegin>")
    LK_ERR << "DiagGmm: expected <DiagGMM>, got " << token;
  ReadToken(is, binary, &token);
  if (token == "<GCONSTS>") {
    VectorF g;
    ReadKaldiVector(is, binary, &g);  // recomputed below
    ReadToken(is, binary, &token);
  }
  if (token != "<WEIGHTS>") LK_ERR << "DiagGmm: expected <WEIGHTS>, got " << token;
  ReadKaldiVector(is, binary, &weights_);
  ExpectToken(is, binary, "<MEANS_INVVARS>");
  ReadKaldiMatrix(is, binary, &means_invvars_);
  ExpectToken(is, binary, "<INV_VARS>");
  ReadKaldiMatrix(is, binary, &inv_vars_);
  ReadToken(is, binary, &token);
  if (token != "</DiagGMM>" && token != "<DiagGMMEnd>")
    LK_ERR << "DiagGmm: expected </DiagGMM>, got " << token;
  if (weights_.size() == 0 || means_invvars_.rows() != weights_.size() ||
      inv_vars_.rows() != weights_.size() ||
      inv_vars_.cols() != means_invvars_.cols() || inv_vars_.cols() == 0)
    LK_ERR << "DiagGmm: inconsistent sizes: " << weights_.size()
           << " weights, means " << means_invvars_.rows() << "x"
           << means_invvars_.cols() << ", inv_vars " << inv_vars_.rows() << "x"
           << inv_vars_.cols();
  if (!(inv_vars_.minCoeff() > 0.0f))
    LK_ERR << "DiagGmm: inverse variances must be positive";
  ComputeGconsts();
}

}  // namespace lipkit
