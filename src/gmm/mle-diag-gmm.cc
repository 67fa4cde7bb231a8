// gmm/mle-diag-gmm.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).

// GCC 12 with AVX-512 reports false -Wmaybe-uninitialized inside Eigen's
// vectorised reductions (sum, maxCoeff) of float data.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include "gmm/mle-diag-gmm.h"

#include <Eigen/Dense>
#include <cmath>

#include "base/log.h"
#include "matrix/kaldi-matrix.h"
#include "util/io-funcs.h"

namespace lipkit {

void MleDiagGmmOptions::Register(OptionsItf *opts) {
  opts->Register("min-variance", &min_variance, "Variance floor (absolute)");
  opts->Register("min-gaussian-weight", &min_gaussian_weight,
                 "Minimum weight below which a Gaussian is removed");
  opts->Register("min-gaussian-occupancy", &min_gaussian_occupancy,
                 "Minimum occupancy to update a Gaussian");
  opts->Register("remove-low-count-gaussians", &remove_low_count_gaussians,
                 "Remove Gaussians whose weight is below --min-gaussian-weight");
}

void MleDiagGmmOptions::Validate() const {
  if (!(min_variance > 0.0f))
    LK_ERR << "--min-variance must be positive, got " << min_variance;
  if (!(min_gaussian_weight >= 0.0f && min_gaussian_weight < 1.0f))
    LK_ERR << "--min-gaussian-weight must be in [0, 1), got "
           << min_gaussian_weight;
  if (!(min_gaussian_occupancy >= 0.0f))
    LK_ERR << "--min-gaussian-occupancy must be >= 0";
}

void AccumDiagGmm::Resize(int32 num_gauss, int32 dim) {
  occupancy_.setZero(num_gauss);
  mean_accs_.setZero(num_gauss, dim);
  variance_accs_.setZero(num_gauss, dim);
}

void AccumDiagGmm::AccumulateFromPosteriors(const MatrixF &feats,
                                            const MatrixF &posteriors) {
  LK_ASSERT(posteriors.rows() == feats.rows() && posteriors.cols() == NumGauss() &&
            feats.cols() == Dim());
  MatrixD x = feats.cast<double>();
  MatrixD p = posteriors.cast<double>();
  occupancy_ += p.colwise().sum().transpose();
  mean_accs_.noalias() += p.transpose() * x;
  variance_accs_.noalias() += p.transpose() * x.array().square().matrix();
}

double AccumDiagGmm::AccumulateFromGmm(const DiagGmm &gmm, const MatrixF &feats,
                                       const VectorF *frame_weights) {
  VectorF ll;
  MatrixF post;
  gmm.ComponentPosteriors(feats, &ll, &post);
  if (frame_weights) {
    post.array().colwise() *= frame_weights->array();
    AccumulateFromPosteriors(feats, post);
    return ll.cast<double>().dot(frame_weights->cast<double>());
  }
  AccumulateFromPosteriors(feats, post);
  return ll.cast<double>().sum();
}

void AccumDiagGmm::Add(const AccumDiagGmm &other) {
  if (other.NumGauss() != NumGauss() || other.Dim() != Dim())
    LK_ERR << "AccumDiagGmm: adding statistics of size " << other.NumGauss()
           << "x" << other.Dim() << " to " << NumGauss() << "x" << Dim();
  occupancy_ += other.occupancy_;
  mean_accs_ += other.mean_accs_;
  variance_accs_ += other.variance_accs_;
}

void AccumDiagGmm::Write(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "<GMMACCS>");
  WriteToken(os, binary, "<VECSIZE>");
  WriteBasicType(os, binary, Dim());
  WriteToken(os, binary, "<NUMCOMPONENTS>");
  WriteBasicType(os, binary, NumGauss());
  WriteToken(os, binary, "<FLAGS>");
  WriteBasicType(os, binary, static_cast<int32>(15));  // kGmmAll
  if (!binary) os << "\n";
  WriteToken(os, binary, "<OCCUPANCY>");
  WriteKaldiVector(os, binary, occupancy_);
  WriteToken(os, binary, "<MEANACCS>");
  WriteKaldiMatrix(os, binary, mean_accs_);
  WriteToken(os, binary, "<DIAGVARACCS>");
  WriteKaldiMatrix(os, binary, variance_accs_);
  WriteToken(os, binary, "</GMMACCS>");
  if (!binary) os << "\n";
}

void AccumDiagGmm::Read(std::istream &is, bool binary, bool add) {
  ExpectToken(is, binary, "<GMMACCS>");
  ExpectToken(is, binary, "<VECSIZE>");
  int32 dim, num_gauss, flags;
  ReadBasicType(is, binary, &dim);
  ExpectToken(is, binary, "<NUMCOMPONENTS>");
  ReadBasicType(is, binary, &num_gauss);
  ExpectToken(is, binary, "<FLAGS>");
  ReadBasicType(is, binary, &flags);
  if (dim <= 0 || num_gauss <= 0)
    LK_ERR << "AccumDiagGmm: bad sizes " << num_gauss << "x" << dim;
  VectorD occ;
  MatrixD mean, var;
  ExpectToken(is, binary, "<OCCUPANCY>");
  ReadKaldiVector(is, binary, &occ);
  ExpectToken(is, binary, "<MEANACCS>");
  ReadKaldiMatrix(is, binary, &mean);
  ExpectToken(is, binary, "<DIAGVARACCS>");
  ReadKaldiMatrix(is, binary, &var);
  ExpectToken(is, binary, "</GMMACCS>");
  if (occ.size() != num_gauss || mean.rows() != num_gauss || mean.cols() != dim ||
      var.rows() != num_gauss || var.cols() != dim)
    LK_ERR << "AccumDiagGmm: statistics do not match their header ("
           << num_gauss << " components, dimension " << dim << ")";
  if (add && NumGauss() > 0) {
    if (num_gauss != NumGauss() || dim != Dim())
      LK_ERR << "AccumDiagGmm: cannot add statistics of size " << num_gauss
             << "x" << dim << " to " << NumGauss() << "x" << Dim();
    occupancy_ += occ;
    mean_accs_ += mean;
    variance_accs_ += var;
  } else {
    occupancy_ = occ;
    mean_accs_ = mean;
    variance_accs_ = var;
  }
}

double GmmAuxf(const AccumDiagGmm &acc, const DiagGmm &gmm) {
  MatrixD means, vars;
  gmm.GetMeans(&means);
  gmm.GetVars(&vars);
  const double log2pi = std::log(2.0 * M_PI);
  double auxf = 0.0;
  for (int32 m = 0; m < acc.NumGauss(); ++m) {
    double occ = acc.occupancy()[m];
    if (occ == 0.0) continue;
    double a = occ * std::log(static_cast<double>(gmm.weights()[m]));
    for (int32 i = 0; i < acc.Dim(); ++i) {
      double mu = means(m, i), v = vars(m, i);
      double sq = acc.variance_accs()(m, i) - 2.0 * mu * acc.mean_accs()(m, i) +
                  occ * mu * mu;
      a -= 0.5 * (occ * (log2pi + std::log(v)) + sq / v);
    }
    auxf += a;
  }
  return auxf;
}

void MleDiagGmmUpdate(const MleDiagGmmOptions &opts, const AccumDiagGmm &acc,
                      DiagGmm *gmm, double *objf_change, double *count,
                      int32 *floored, int32 *removed) {
  if (acc.NumGauss() != gmm->NumGauss() || acc.Dim() != gmm->Dim())
    LK_ERR << "MleDiagGmmUpdate: statistics are " << acc.NumGauss() << "x"
           << acc.Dim() << ", the GMM " << gmm->NumGauss() << "x" << gmm->Dim();
  *floored = 0;
  *removed = 0;
  *count = acc.TotalOccupancy();
  *objf_change = 0.0;
  if (*count <= 0.0) return;
  double old_auxf = GmmAuxf(acc, *gmm);
  MatrixD means, vars;
  gmm->GetMeans(&means);
  gmm->GetVars(&vars);
  VectorD w = acc.occupancy() / *count;
  for (int32 m = 0; m < acc.NumGauss(); ++m) {
    double occ = acc.occupancy()[m];
    if (occ <= opts.min_gaussian_occupancy || occ <= 0.0) continue;
    for (int32 i = 0; i < acc.Dim(); ++i) {
      double mu = acc.mean_accs()(m, i) / occ;
      double v = acc.variance_accs()(m, i) / occ - mu * mu;
      if (v < opts.min_variance) {
        v = opts.min_variance;
        ++*floored;
      }
      means(m, i) = mu;
      vars(m, i) = v;
    }
  }
  // A zero weight makes log w -inf; keep a tiny positive weight for
  // components that cannot be removed.
  for (int32 m = 0; m < w.size(); ++m) w[m] = std::max(w[m], 1.0e-20);
  w /= w.sum();
  gmm->SetParams(w, means, vars);
  *objf_change = GmmAuxf(acc, *gmm) - old_auxf;
  if (opts.remove_low_count_gaussians) {
    for (int32 m = gmm->NumGauss() - 1; m >= 0 && gmm->NumGauss() > 1; --m)
      if (gmm->weights()[m] < opts.min_gaussian_weight) {
        gmm->RemoveComponent(m);
        ++*removed;
      }
  }
}

}  // namespace lipkit
