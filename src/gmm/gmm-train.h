// gmm/gmm-train.h -- the steps of GMM-HMM training that the programs share:
// flat-start initialisation and forced alignment of one utterance.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_GMM_GMM_TRAIN_H_
#define LIPKIT_GMM_GMM_TRAIN_H_

#include <string>
#include <vector>

#include "gmm/am-diag-gmm.h"
#include "hmm/hmm-align.h"
#include "hmm/training-graph.h"
#include "tree/context-dep.h"

namespace lipkit {

/// Global mean and variance of features, accumulated in double.
class FeatureMoments {
 public:
  void Accumulate(const MatrixF &feats);
  int64 Count() const { return count_; }
  int32 Dim() const { return static_cast<int32>(sum_.size()); }
  /// Mean and (biased) variance; throws if nothing was accumulated.
  void Get(VectorD *mean, VectorD *var) const;

 private:
  VectorD sum_, sumsq_;
  int64 count_ = 0;
};

/// Kaldi's gmm-init-mono: the monophone tree (one pdf per pdf class of
/// each phone, or of each set in shared_phones), the transition model
/// with the topology's probabilities, and one Gaussian per pdf with the
/// given mean and variance.  Phones of the topology not in any set of
/// shared_phones get their own pdfs.
void InitMonophoneModel(const HmmTopology &topo,
                        const std::vector<std::vector<int32>> &shared_phones,
                        const VectorD &mean, const VectorD &var,
                        ContextDependency *tree, TransitionModel *trans_model,
                        AmDiagGmm *am);

/// Reads Kaldi's phone-sets file (one set of phone ids per line).
void ReadPhoneSets(const std::string &rxfilename,
                   std::vector<std::vector<int32>> *sets);

enum class AlignStatus { kOk, kUnknownWord, kTooShort, kNoPath };

/// Forced alignment of one utterance: builds the graph of `words` with the
/// pdfs `tree` gives each state in its phone context, checks it fits in
/// the frames, and runs Viterbi with beam and retry beam.  *message
/// explains a failure; *retried is set if the retry beam was used.  If
/// graph_seconds is not null, the time spent building the graph is added
/// to it.
AlignStatus AlignUtterance(const TransitionModel &trans_model,
                           const ContextDependency &tree,
                           const AmDiagGmm &am, const Lexicon &lexicon,
                           const TrainingGraphOptions &graph_opts,
                           const AlignConfig &align_config,
                           float acoustic_scale, const MatrixF &feats,
                           const std::vector<int32> &words,
                           std::vector<int32> *alignment, double *score,
                           bool *retried, std::string *message,
                           double *graph_seconds = nullptr);

/// Forced alignment of one utterance on a graph already built (and given
/// its transition weights): checks the graph fits in the frames, then
/// Viterbi with beam and retry beam.  The graph's pdfs must be the model's
/// (CheckAlignGraph).
AlignStatus AlignCompiledUtterance(const AlignGraph &graph, const AmDiagGmm &am,
                                   const AlignConfig &align_config,
                                   float acoustic_scale, const MatrixF &feats,
                                   std::vector<int32> *alignment, double *score,
                                   bool *retried, std::string *message);

/// The counts an alignment program keeps over its utterances, shared by
/// gmm-align and gmm-align-compiled: Record() logs a retry or a failure
/// naming the utterance, Summary() is the final log line, Succeeded() the
/// exit decision (something aligned, failures within --max-fail-frac).
class AlignTally {
 public:
  /// Counts one utterance; true if it aligned (the alignment may be written).
  bool Record(const std::string &key, AlignStatus status, bool retried,
              float retry_beam, const std::string &message, double score,
              int64 num_frames);
  /// An utterance that failed before alignment (no transcript, bad graph).
  void Fail() { ++num_err_; }
  /// "Done N, errors on E, retried R; average score per frame ... over F
  /// frames (X frames per second" followed by `extra` and ")."
  std::string Summary(double seconds, const std::string &extra = "") const;
  bool Succeeded(float max_fail_frac) const {
    return num_done_ > 0 && num_err_ <= max_fail_frac * (num_done_ + num_err_);
  }

 private:
  int64 num_done_ = 0, num_err_ = 0, num_retried_ = 0, frames_ = 0;
  double tot_like_ = 0.0;
};

}  // namespace lipkit

#endif  // LIPKIT_GMM_GMM_TRAIN_H_
