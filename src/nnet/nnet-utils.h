// nnet/nnet-utils.h -- operations the network programs share: component
// index lists, parameter averaging, prior division, normalisation stats.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_UTILS_H_
#define LIPKIT_NNET_NNET_UTILS_H_

#include <string>
#include <vector>

#include "nnet/nnet-nnet.h"

namespace lipkit {

/// Parses "0,2,5:7" (0-based component indices; "a:b" is inclusive) for a
/// network of `num` components.  Throws on bad syntax or an index >= num.
void ParseIndexList(const std::string &spec, int32 num,
                    std::vector<int32> *indices);

/// (*out) = weighted average of the models' parameters (weights normalised
/// to sum to 1; empty `weights` means equal).  The models must have the same
/// component types and dims; non-trainable data (normalisation, splice)
/// comes from the first model.  This is how data-parallel jobs are combined.
void AverageNnets(const std::vector<const Nnet<BaseFloat> *> &models,
                  const std::vector<double> &weights, Nnet<BaseFloat> *out);

/// Class priors for turning posteriors into scaled likelihoods:
/// log p(x|s) ~ log p(s|x) - scale * log p(s).
class PdfPrior {
 public:
  /// `counts`: per-class frame counts or probabilities (normalised here).
  /// Classes whose prior is below `floor` get a log-likelihood of -1e10,
  /// so they are never chosen (as Kaldi does for classes never seen).
  PdfPrior(const VectorD &counts, double scale = 1.0, double floor = 1e-10);
  int32 Dim() const { return log_prior_.size(); }
  /// log_post (num_frames x Dim()) -= scale * log prior, in place.
  void SubtractOnLogPost(MatrixF *log_post) const;

 private:
  VectorF log_prior_;  // already multiplied by scale; +1e10 for floored
};

/// Adds the frames of `feats` to per-dim sums (for GlobalNormalize).
void AccumulateFeatureStats(const MatrixF &feats, VectorD *sum,
                            VectorD *sum_sq, double *count);

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_UTILS_H_
