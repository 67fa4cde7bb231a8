// transform/fmllr-diag-gmm.h -- feature-space MLLR (constrained MLLR) for
// diagonal GMMs, as Kaldi's FmllrDiagGmmAccs and
// ComputeFmllrMatrixDiagGmmFull.
//
// The transform W = [A b] (D x (D + 1)) maps x to A x + b.  With
// x+ = [x; 1], the statistics are
//   beta = sum_t w_t,  K = sum_t sum_m gamma_tm (mu_m / var_m) x+^T  (D x D+1),
//   G_i = sum_t sum_m gamma_tm (1 / var_mi) x+ x+^T                 (D+1 x D+1),
// and the auxiliary function is
//   beta log |det A| + tr(W K^T) - 1/2 sum_i w_i G_i w_i^T.
// Gales' row update: w_i = (alpha c_i + k_i) G_i^{-1}, c_i the extended
// cofactor row [A^{-T} row i, 0], alpha the root of the quadratic
// alpha^2 e1 + alpha e2 - beta = 0 with the larger auxiliary function.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_TRANSFORM_FMLLR_DIAG_GMM_H_
#define LIPKIT_TRANSFORM_FMLLR_DIAG_GMM_H_

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "gmm/diag-gmm.h"
#include "matrix/matrix-common.h"
#include "util/options-itf.h"

namespace lipkit {

struct FmllrOptions {
  std::string update_type = "full";  ///< "full", "diag", "offset" or "none"
  float min_count = 500.0f;  ///< fewer frames: keep the starting transform
  int32 num_iters = 40;      ///< sweeps over the rows (full update)
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

class FmllrDiagGmmAccs {
 public:
  FmllrDiagGmmAccs() {}
  explicit FmllrDiagGmmAccs(int32 dim) { Init(dim); }
  void Init(int32 dim);
  int32 Dim() const { return static_cast<int32>(G_.size()); }
  double beta() const { return beta_; }
  const MatrixD &K() const { return K_; }
  const std::vector<MatrixD> &G() const { return G_; }

  /// Adds frames (T x Dim) of one GMM with its own component posteriors,
  /// frame t weighted by weights(t) (1 if null).  Returns the weighted sum
  /// of the frames' log-likelihoods.
  double AccumulateFromGmm(const DiagGmm &gmm, const MatrixF &feats,
                           const VectorF *weights);
  /// Adds frames with given posteriors (T x NumGauss, weights applied).
  void AccumulateFromPosteriors(const DiagGmm &gmm, const MatrixF &feats,
                                const MatrixF &posteriors);

  /// Estimates *transform (Dim x (Dim + 1); its value on entry is the
  /// starting point, e.g. [I 0]).  With beta <= opts.min_count it is left
  /// unchanged and *objf_impr is 0 (false is returned: not updated).
  /// *objf_impr: auxiliary-function improvement (total, not per frame).
  bool Update(const FmllrOptions &opts, MatrixD *transform, double *objf_impr,
              std::vector<double> *objf_per_iter) const;

 private:
  double beta_ = 0.0;
  MatrixD K_;
  std::vector<MatrixD> G_;
};

/// The fMLLR auxiliary function of w (Dim x (Dim + 1)) given the stats.
double FmllrAuxf(double beta, const MatrixD &K, const std::vector<MatrixD> &G,
                 const MatrixD &w);

/// Kaldi's ComputeFmllrMatrixDiagGmmFull: num_iters sweeps of the row
/// update from *w.  *objf_per_iter (if not null): the auxiliary function
/// before the first and after every sweep.  Returns the improvement; if the
/// result is worse than the start, *w is left as it was and 0 returned.
double ComputeFmllrFull(double beta, const MatrixD &K,
                        const std::vector<MatrixD> &G, int32 num_iters,
                        MatrixD *w, std::vector<double> *objf_per_iter);
/// Diagonal A and an offset (Kaldi's ComputeFmllrMatrixDiagGmmDiagonal);
/// *w's square part must be diagonal.
double ComputeFmllrDiagonal(double beta, const MatrixD &K,
                            const std::vector<MatrixD> &G, MatrixD *w);
/// Offset only, A kept (Kaldi's ComputeFmllrMatrixDiagGmmOffset).
double ComputeFmllrOffset(const MatrixD &K, const std::vector<MatrixD> &G,
                          MatrixD *w);

}  // namespace lipkit

#endif  // LIPKIT_TRANSFORM_FMLLR_DIAG_GMM_H_
