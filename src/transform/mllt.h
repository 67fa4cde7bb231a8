// transform/mllt.h -- maximum likelihood linear transform (semi-tied
// covariance, Gales 1999), as Kaldi's MlltAccs: a square transform A of the
// features under which diagonal-covariance Gaussians fit best.
//
// Statistics, per feature dimension i:
//   G_i = sum_t sum_m gamma_tm (1 / var_mi) (x_t - mu_m)(x_t - mu_m)^T
// and beta = sum_t sum_m gamma_tm.  The auxiliary function of A (rows a_i) is
//   beta log |det A| - 1/2 sum_i a_i G_i a_i^T,
// raised row by row: a_i = c_i G_i^{-1} sqrt(beta / (c_i G_i^{-1} c_i^T)),
// c_i the i'th row of the cofactor matrix (A^{-T} up to a scale).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_TRANSFORM_MLLT_H_
#define LIPKIT_TRANSFORM_MLLT_H_

#include <istream>
#include <ostream>
#include <random>
#include <vector>

#include "gmm/diag-gmm.h"
#include "matrix/matrix-common.h"

namespace lipkit {

class MlltAccs {
 public:
  MlltAccs() {}
  explicit MlltAccs(int32 dim) { Init(dim); }
  void Init(int32 dim);
  int32 Dim() const { return static_cast<int32>(G_.size()); }
  double beta() const { return beta_; }
  const std::vector<MatrixD> &G() const { return G_; }

  /// Kaldi's --rand-prune: in AccumulateFromGmm a weighted posterior p below
  /// rand_prune becomes rand_prune with probability p / rand_prune and 0
  /// otherwise (unbiased, fewer Gaussians per frame).  0 (the default)
  /// keeps every posterior.  The generator is seeded, so runs repeat.
  void SetRandPrune(float rand_prune, uint32 seed);

  /// Adds frames (T x Dim) of one GMM with its own component posteriors,
  /// frame t weighted by weights(t) (1 if null).  Returns the weighted sum
  /// of the frames' log-likelihoods.
  double AccumulateFromGmm(const DiagGmm &gmm, const MatrixF &feats,
                           const VectorF *weights);
  /// Adds frames with given component posteriors (T x NumGauss, weights
  /// already applied).
  void AccumulateFromPosteriors(const DiagGmm &gmm, const MatrixF &feats,
                                const MatrixF &posteriors);
  void Add(const MlltAccs &other);

  /// Kaldi's <MlltAccs> layout (beta, dim, <G>, the G_i packed symmetric
  /// in double, as Kaldi writes them).  With add, sums (dimensions must agree; throws naming both).
  void Read(std::istream &is, bool binary, bool add);
  void Write(std::ostream &os, bool binary) const;

 private:
  double beta_ = 0.0;
  std::vector<MatrixD> G_;
  float rand_prune_ = 0.0f;
  std::mt19937 rng_;
};

/// The MLLT auxiliary function beta log|det A| - 1/2 sum_i a_i G_i a_i^T.
double MlltAuxf(double beta, const std::vector<MatrixD> &G, const MatrixD &a);

/// Gales' row-by-row update of *a (Dim x Dim, e.g. the identity) for
/// num_iters sweeps over the rows (Kaldi: 200).  *objf_impr: total
/// improvement of the auxiliary function; *objf_per_iter (if not null): its
/// value before the first and after every sweep (num_iters + 1 values).
/// Logs the improvement per frame.  Throws if the statistics are empty or
/// singular, or if a row update lowers the objective.
void MlltUpdate(double beta, const std::vector<MatrixD> &G, int32 num_iters,
                MatrixD *a, double *objf_impr,
                std::vector<double> *objf_per_iter);

}  // namespace lipkit

#endif  // LIPKIT_TRANSFORM_MLLT_H_
