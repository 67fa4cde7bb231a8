// seq/smbr-train.h -- sequence training of a network with the lattice-free
// sMBR objective (seq/smbr.h): one SGD step per utterance, since the
// objective couples all the frames of an utterance.
//
// The network's outputs become pseudo log-likelihoods, log-posterior minus
// prior-scale * log-prior; the sMBR derivative with respect to them is
// carried through the log-softmax to the logits, and an optional frame
// cross-entropy term (weight xent_regularize) is added there.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_SEQ_SMBR_TRAIN_H_
#define LIPKIT_SEQ_SMBR_TRAIN_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hmm/transition-model.h"
#include "nnet/nnet-nnet.h"
#include "nnet/nnet-train.h"
#include "nnet/nnet-utils.h"
#include "seq/den-graph.h"
#include "seq/smbr.h"
#include "util/options-itf.h"

namespace lipkit {

/// Per-utterance sMBR training: the SGD options every trainer shares (the
/// step is per utterance, on the gradient summed over its frames: far below
/// cross-entropy's 0.008 per 256-frame minibatch, as Kaldi's nnet1 sequence
/// training uses 1e-5) and the sequence objective's own.
struct SmbrTrainOptions : SgdTrainOptions {
  SmbrTrainOptions() : SgdTrainOptions(1e-5, 0.0, 5) {}
  double acoustic_scale = 0.1;
  /// Weight of the frame cross-entropy added to the loss (0: none).
  double xent_regularize = 0.0;
  /// Colon-separated phone ids; frames whose reference pdf belongs to one
  /// of them are left out of the accuracy (A = 0 for every state).
  std::string silence_phones;
  double prior_scale = 1.0;
  double prior_floor = 1e-10;
  int32 num_iters = 4;
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// Everything an epoch needs besides the data and the network.
struct SmbrSetup {
  DenGraph graph;
  std::unique_ptr<PdfPrior> prior;
  /// Per pdf: true if it belongs to a silence phone (excluded frames).
  std::vector<bool> silence_pdf;
  /// Frames of one training pass if known (0: unknown), for the ETA of the
  /// progress lines.
  int64 train_frames = 0;
};

/// Reads phone sequences (int32 vectors, e.g. ali-to-phones output),
/// replaces each phone p by phone_map[p] if `phone_map` is non-empty
/// (PdfEquivalentPhoneMap), and estimates the n-gram; logs its size and
/// perplexity.  Throws on ids <= 0 or outside the map.
void EstimatePhoneLmFromTable(const std::string &phones_rspecifier,
                              const std::vector<int32> &phone_map,
                              const PhoneLmOptions &opts, PhoneLm *lm);

/// Per-pdf frame counts of pdf alignments (int32 vectors), for the prior.
/// Throws if a pdf id is outside [0, num_pdfs).
void CountPdfs(const std::string &ali_rspecifier, int32 num_pdfs,
               VectorD *counts);

/// Fills `setup` from the parts: silence pdfs from the transition model
/// and opts.silence_phones, the prior from `counts` (num_pdfs entries).
void InitSmbrSetup(const TransitionModel &trans_model, const PhoneLm &lm,
                   const DenGraphOptions &graph_opts, const VectorD &counts,
                   const SmbrTrainOptions &opts, SmbrSetup *setup);

/// The sMBR of one utterance from the network's output (posteriors, or
/// log-posteriors if `log_output`; T x pdfs): pseudo log-likelihoods
/// log y - prior, forward-backward over `graph`, and, if `diff` is non-null,
/// the derivative of the loss -F with respect to the softmax input (the
/// logits), -(g - y sum_k g_k) with g = dF/dloglike, ready for Backprop.
/// Returns false as ComputeSmbr does.
bool ComputeSmbrFromOutput(const DenGraph &graph, const PdfPrior &prior,
                           const MatrixF &output, bool log_output,
                           const std::vector<int32> &ref,
                           double acoustic_scale, SmbrResult *result,
                           MatrixF *diff);

/// Outcome of one pass.
struct SmbrEpochResult {
  double objective = 0.0;  ///< sum over utterances of c_avg
  double num_scored = 0.0; ///< frames with a (non-silence) reference
  XentStats xent;          ///< frame cross-entropy and accuracy
  int32 num_done = 0, num_failed = 0;
  double seconds = 0.0, graph_seconds = 0.0;
  /// Expected state accuracy in [0, 1].
  double Accuracy() const { return num_scored > 0 ? objective / num_scored : 0.0; }
  double FramesPerSecond() const {
    return seconds > 0 ? xent.num_frames / seconds : 0.0;
  }
};

/// One pass over `source` in its order: with `train`, an SGD step per
/// utterance at `learn_rate`; otherwise evaluation.  The network must end
/// in <Softmax> or <LogSoftmax> with one output per pdf.  Utterances that
/// fail (bad dims, NaN, lengths, target ids, no path) are warned about and
/// counted; more than opts.max_fail_frac of them is an error.
SmbrEpochResult RunSmbrEpoch(FrameSource *source, bool train,
                             const SmbrTrainOptions &opts,
                             const SmbrSetup &setup, double learn_rate,
                             int64 expected_frames, Nnet<BaseFloat> *nnet);

/// sMBR as the epoch driver's objective (nnet/nnet-epoch-driver.h): the
/// loss it minimises is minus the expected state accuracy (in [0, 1]), the
/// curve shows the accuracy and the frame accuracy in %.
class SmbrEpochObjective : public EpochObjective {
 public:
  /// `setup` is not owned and must outlive the objective.
  SmbrEpochObjective(const FrameSourceMaker &make_train,
                     const FrameSourceMaker &make_heldout,
                     const SmbrTrainOptions &opts, const SmbrSetup &setup)
      : make_train_(make_train), make_heldout_(make_heldout), opts_(opts),
        setup_(setup) {}
  const char *Name() const override { return "sMBR objective"; }
  const char *CurveName() const override { return "smbr%"; }
  bool HasHeldOut() const override { return static_cast<bool>(make_heldout_); }
  EpochStats Train(int32 iter, double learn_rate, int64 expected_frames,
                   Nnet<BaseFloat> *nnet) override;
  EpochStats HeldOut(int32 iter, Nnet<BaseFloat> *nnet) override;
  std::string DescribeLoss(double loss) const override;

 private:
  FrameSourceMaker make_train_, make_heldout_;
  SmbrTrainOptions opts_;
  const SmbrSetup &setup_;
};

/// opts.num_iters epochs at a constant learning rate (Kaldi's sequence
/// training does not halve), each followed by a held-out pass if
/// `make_heldout` is set: EpochDriver with the constant schedule over
/// SmbrEpochObjective.  With a non-empty `dir`: nnet.init, nnet.iter<N>,
/// state and curve.tsv (one line per epoch) go there and a run resumes
/// after the last finished epoch.  *nnet holds the initial model and
/// receives the last one.
void TrainSmbr(const FrameSourceMaker &make_train,
               const FrameSourceMaker &make_heldout,
               const SmbrTrainOptions &opts, const SmbrSetup &setup,
               const std::string &dir, Nnet<BaseFloat> *nnet);

}  // namespace lipkit

#endif  // LIPKIT_SEQ_SMBR_TRAIN_H_
