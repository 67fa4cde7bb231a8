// gmm/am-diag-gmm.h -- the GMM acoustic model (one DiagGmm per pdf), its
// statistics, mixing up, and the model file (TransitionModel followed by
// the AmDiagGmm, as Kaldi's final.mdl).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_GMM_AM_DIAG_GMM_H_
#define LIPKIT_GMM_AM_DIAG_GMM_H_

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "gmm/diag-gmm.h"
#include "gmm/mle-diag-gmm.h"
#include "hmm/transition-model.h"

namespace lipkit {

class AmDiagGmm {
 public:
  /// `num_pdfs` copies of a single-Gaussian GMM with `mean` and `var`.
  void Init(int32 num_pdfs, const VectorD &mean, const VectorD &var);
  int32 NumPdfs() const { return static_cast<int32>(gmms_.size()); }
  int32 Dim() const { return gmms_.empty() ? 0 : gmms_[0].Dim(); }
  int32 NumGauss() const;
  const DiagGmm &GetPdf(int32 pdf) const { return gmms_[pdf]; }
  DiagGmm &GetPdf(int32 pdf) { return gmms_[pdf]; }

  /// Log-likelihoods of all frames under each pdf in `pdfs`:
  /// T x pdfs.size(), computed with one product over the stacked Gaussians.
  void LogLikelihoods(const MatrixF &feats, const std::vector<int32> &pdfs,
                      MatrixF *loglikes) const;

  /// Kaldi's SplitByCount: targets proportional to occupancy^power (at
  /// least the current number, at most occupancy / min_count), total
  /// `target_components`; then each pdf's GMM is split.
  void SplitByCount(const VectorD &state_occs, int32 target_components,
                    float perturb_factor, float power, float min_count,
                    std::mt19937 *rng);

  /// Kaldi's MergeByCount: targets proportional to occupancy^power (from
  /// one per pdf, at most occupancy / min_count, at least 1), total
  /// `target_components`; each pdf with more Gaussians than its target is
  /// merged down to it (DiagGmm::Merge).
  void MergeByCount(const VectorD &state_occs, int32 target_components,
                    float power, float min_count);

  void Read(std::istream &is, bool binary);
  void Write(std::ostream &os, bool binary) const;

 private:
  std::vector<DiagGmm> gmms_;
};

/// Statistics of every pdf of an AmDiagGmm.
class AccumAmDiagGmm {
 public:
  void Init(const AmDiagGmm &am);
  int32 NumAccs() const { return static_cast<int32>(accs_.size()); }
  AccumDiagGmm &GetAcc(int32 pdf) { return accs_[pdf]; }
  const AccumDiagGmm &GetAcc(int32 pdf) const { return accs_[pdf]; }
  double TotalOccupancy() const;
  void Read(std::istream &is, bool binary, bool add);
  void Write(std::ostream &os, bool binary) const;

 private:
  std::vector<AccumDiagGmm> accs_;
};

/// EM update of every pdf; logs the per-frame gain.  Returns the total
/// auxiliary-function change and *count the total occupancy.
void MleAmDiagGmmUpdate(const MleDiagGmmOptions &opts,
                        const AccumAmDiagGmm &accs, AmDiagGmm *am,
                        double *objf_change, double *count);

/// Adds the statistics of one utterance given its alignment: each pdf's
/// frames with that pdf's component posteriors, and one count per frame's
/// transition-id into trans_accs (size NumTransitionIds + 1).  Returns the
/// total log-likelihood of the aligned frames.
double AccumulateFromAlignment(const TransitionModel &trans_model,
                               const AmDiagGmm &am, const MatrixF &feats,
                               const std::vector<int32> &alignment,
                               AccumAmDiagGmm *accs, VectorD *trans_accs);

/// Reads a model file (transition model, then acoustic model) written by
/// WriteGmmModel or by Kaldi.
void ReadGmmModel(const std::string &rxfilename, TransitionModel *trans_model,
                  AmDiagGmm *am);
/// Writes atomically (temporary file, then rename) when wxfilename is a
/// plain file; otherwise (pipe, stdout) directly.
void WriteGmmModel(const std::string &wxfilename, bool binary,
                   const TransitionModel &trans_model, const AmDiagGmm &am);

}  // namespace lipkit

#endif  // LIPKIT_GMM_AM_DIAG_GMM_H_
