// gmm/diag-gmm.h -- a diagonal-covariance Gaussian mixture, stored as Kaldi
// stores it: gconsts, weights, means * inv_vars and inv_vars.
//
// Log-likelihoods of many frames at once are two matrix products:
//   loglike(t, m) = gconst(m) + x_t . (mu_m / var_m) - 0.5 x_t^2 . (1 / var_m)
// with gconst(m) = log w_m - 0.5 (D log 2 pi + sum log var_m + sum mu_m^2 / var_m).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_GMM_DIAG_GMM_H_
#define LIPKIT_GMM_DIAG_GMM_H_

#include <istream>
#include <ostream>
#include <random>

#include "base/types.h"
#include "matrix/matrix-common.h"

namespace lipkit {

class DiagGmm {
 public:
  DiagGmm() {}
  DiagGmm(int32 num_gauss, int32 dim) { Resize(num_gauss, dim); }
  void Resize(int32 num_gauss, int32 dim);
  int32 NumGauss() const { return static_cast<int32>(weights_.size()); }
  int32 Dim() const { return static_cast<int32>(means_invvars_.cols()); }

  /// Sets all parameters (rows are components) and computes gconsts.
  /// Variances must be positive.
  void SetParams(const VectorD &weights, const MatrixD &means,
                 const MatrixD &vars);
  void GetMeans(MatrixD *means) const;
  void GetVars(MatrixD *vars) const;
  const VectorF &weights() const { return weights_; }
  const VectorF &gconsts() const { return gconsts_; }

  /// Per-component log-likelihoods (weights included), T x NumGauss.
  void LogLikelihoods(const MatrixF &feats, MatrixF *loglikes) const;
  /// Per-frame log-likelihood of the mixture, length T.
  void LogLikelihood(const MatrixF &feats, VectorF *loglikes) const;
  /// Per-frame log-likelihood and component posteriors (T x NumGauss).
  void ComponentPosteriors(const MatrixF &feats, VectorF *loglikes,
                           MatrixF *posteriors) const;

  /// Splits the heaviest components until there are `target` (Kaldi's
  /// DiagGmm::Split): weight halved, means moved by
  /// +-perturb_factor * stddev * N(0,1) per dimension.
  void Split(int32 target, float perturb_factor, std::mt19937 *rng);
  /// Merges pairs of components until there are `target` (Kaldi's
  /// DiagGmm::Merge): each time the pair whose merge loses the least
  /// likelihood, 0.5 (w log|S| - w_i log|S_i| - w_j log|S_j|), by the
  /// moment-matched Gaussian (weights add; mean and variance keep the
  /// pair's first and second moments).
  void Merge(int32 target);
  /// Removes component m.
  void RemoveComponent(int32 m);

  /// Kaldi's <DiagGMM> token form.
  void Read(std::istream &is, bool binary);
  void Write(std::ostream &os, bool binary) const;

 private:
  void ComputeGconsts();
  VectorF gconsts_, weights_;
  MatrixF means_invvars_, inv_vars_;  // NumGauss x Dim
};

/// log(sum(exp(v))) of each row.
void LogSumExpRows(const MatrixF &m, VectorF *out);

}  // namespace lipkit

#endif  // LIPKIT_GMM_DIAG_GMM_H_
