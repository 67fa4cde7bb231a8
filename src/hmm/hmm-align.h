// hmm/hmm-align.h -- Viterbi forced alignment and forward-backward over an
// AlignGraph.
//
// Scores: path score = sum of arc weights + acoustic_scale * sum of frame
// log-likelihoods; loglikes is T x graph.pdfs.size() (column j is the pdf
// graph.pdfs[j]).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_HMM_HMM_ALIGN_H_
#define LIPKIT_HMM_HMM_ALIGN_H_

#include <utility>
#include <vector>

#include "base/types.h"
#include "hmm/training-graph.h"
#include "matrix/matrix-common.h"
#include "util/options-itf.h"

namespace lipkit {

struct AlignConfig {
  float beam = 200.0f;       ///< Viterbi pruning beam (Kaldi's default)
  float retry_beam = 0.0f;   ///< if > beam, retried with this beam on failure
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// Best path of exactly T = loglikes.rows() frames with pruning `beam`
/// (score relative to the best node at each frame).  Returns false if no
/// path reaches the end within the beam (or T is 0).
bool ViterbiAlign(const AlignGraph &graph, const MatrixF &loglikes,
                  float acoustic_scale, float beam,
                  std::vector<int32> *alignment, double *score);

/// Kaldi's beam then retry-beam logic.  *retried is set if the first beam
/// failed.
bool AlignWithRetry(const AlignGraph &graph, const MatrixF &loglikes,
                    float acoustic_scale, const AlignConfig &config,
                    std::vector<int32> *alignment, double *score,
                    bool *retried);

/// Frame-level posteriors of transition-ids: per frame, (tid, posterior)
/// pairs summed over the arcs with that tid.
typedef std::vector<std::vector<std::pair<int32, float>>> Posterior;

/// Exact forward-backward in log space (no pruning).  Returns the total
/// log-score, or -inf (leaving *post empty) if no path exists.
double ForwardBackward(const AlignGraph &graph, const MatrixF &loglikes,
                       float acoustic_scale, Posterior *post);

}  // namespace lipkit

#endif  // LIPKIT_HMM_HMM_ALIGN_H_
