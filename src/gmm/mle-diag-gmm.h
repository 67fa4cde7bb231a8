// gmm/mle-diag-gmm.h -- sufficient statistics of a diagonal GMM and the
// maximum-likelihood (EM) update with variance flooring.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_GMM_MLE_DIAG_GMM_H_
#define LIPKIT_GMM_MLE_DIAG_GMM_H_

#include <istream>
#include <ostream>

#include "gmm/diag-gmm.h"
#include "util/options-itf.h"

namespace lipkit {

struct MleDiagGmmOptions {
  float min_variance = 0.001f;        ///< variance floor (absolute)
  float min_gaussian_weight = 1.0e-05f;  ///< lighter components are removed
  float min_gaussian_occupancy = 10.0f;  ///< less-occupied components are not updated
  bool remove_low_count_gaussians = true;
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// Zeroth, first and second order statistics per component, in double.
class AccumDiagGmm {
 public:
  AccumDiagGmm() {}
  AccumDiagGmm(int32 num_gauss, int32 dim) { Resize(num_gauss, dim); }
  void Resize(int32 num_gauss, int32 dim);
  int32 NumGauss() const { return static_cast<int32>(occupancy_.size()); }
  int32 Dim() const { return static_cast<int32>(mean_accs_.cols()); }

  /// Accumulates frames with the GMM's own component posteriors, each frame
  /// weighted by frame_weights (or 1 if null).  Returns the sum of weighted
  /// frame log-likelihoods.
  double AccumulateFromGmm(const DiagGmm &gmm, const MatrixF &feats,
                           const VectorF *frame_weights);
  /// Accumulates with given posteriors (T x NumGauss).
  void AccumulateFromPosteriors(const MatrixF &feats, const MatrixF &posteriors);
  void Add(const AccumDiagGmm &other);

  double TotalOccupancy() const { return occupancy_.sum(); }
  const VectorD &occupancy() const { return occupancy_; }
  const MatrixD &mean_accs() const { return mean_accs_; }
  const MatrixD &variance_accs() const { return variance_accs_; }

  /// Kaldi's <GMMACCS> form (flags "mvw" and transitions).
  void Read(std::istream &is, bool binary, bool add);
  void Write(std::ostream &os, bool binary) const;

 private:
  VectorD occupancy_;
  MatrixD mean_accs_, variance_accs_;  // sum of gamma x, sum of gamma x^2
};

/// The EM auxiliary function sum_t sum_m gamma_tm log(w_m N(x_t; mu_m, var_m))
/// of `gmm` given the statistics.
double GmmAuxf(const AccumDiagGmm &acc, const DiagGmm &gmm);

/// Updates weights, means and variances from the statistics.  Components
/// with occupancy below min_gaussian_occupancy keep their old parameters;
/// those whose weight falls below min_gaussian_weight are removed (if
/// allowed and not the last).  Variances are floored at min_variance.
/// *objf_change is the auxiliary-function gain, *count the occupancy;
/// *floored counts floored variance elements, *removed removed components.
void MleDiagGmmUpdate(const MleDiagGmmOptions &opts, const AccumDiagGmm &acc,
                      DiagGmm *gmm, double *objf_change, double *count,
                      int32 *floored, int32 *removed);

}  // namespace lipkit

#endif  // LIPKIT_GMM_MLE_DIAG_GMM_H_
