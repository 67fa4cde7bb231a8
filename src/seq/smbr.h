// seq/smbr.h -- state-level minimum Bayes risk over a denominator graph:
// forward-backward with accuracy propagation (Povey's MPE/sMBR recursions,
// lattice-free as in Kanda et al., Interspeech 2018).
//
// With path probabilities P(path) proportional to
//   initial * prod(arcs) * final * exp(acoustic_scale * sum_t loglike(pdf, t)),
// and A(s, t) = 1 when the pdf of node s is the reference pdf of frame t,
// the objective is the expected number of correct frames
//   F = sum_t sum_s gamma(s, t) A(s, t) = c_avg,
// and with c(s, t) = alpha'(s, t) + beta'(s, t), the expected accuracy of
// the paths through s at t, its exact derivative is
//   dF / d loglike(s, t) = acoustic_scale * gamma(s, t) (c(s, t) - c_avg).
// Everything runs in probabilities scaled to sum to one per frame, in
// double, so no exp or log is taken per arc.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_SEQ_SMBR_H_
#define LIPKIT_SEQ_SMBR_H_

#include <vector>

#include "base/types.h"
#include "matrix/matrix-common.h"
#include "seq/den-graph.h"

namespace lipkit {

/// Results of one utterance.
struct SmbrResult {
  double objective = 0.0;   ///< c_avg: expected correct frames
  double num_scored = 0.0;  ///< frames with a reference (not excluded)
  double log_prob = 0.0;    ///< log total path score (denominator)
  /// Expected frame accuracy in [0, 1] (objective / num_scored).
  double Accuracy() const { return num_scored > 0 ? objective / num_scored : 0.0; }
};

/// Forward-backward over `graph` for loglikes (T x graph.num_pdfs, pseudo
/// log-likelihoods) and the reference pdf per frame (`ref`, size T; -1
/// excludes the frame from the accuracy).  If `grad` is non-null it gets
/// dF/dloglikes (T x num_pdfs); if `gamma_out` is non-null it gets the node
/// posteriors (T x NumNodes()) and `c_out` c(s, t) (same shape).  Returns
/// false (a warning-worthy failure) if no path of T frames exists or the
/// inputs are not finite.
bool ComputeSmbr(const DenGraph &graph, const MatrixF &loglikes,
                 const std::vector<int32> &ref, double acoustic_scale,
                 SmbrResult *result, MatrixF *grad,
                 MatrixD *gamma_out = nullptr, MatrixD *c_out = nullptr);

}  // namespace lipkit

#endif  // LIPKIT_SEQ_SMBR_H_
