// nnet/nnet-train.h -- frame-level cross-entropy training: minibatch SGD
// with momentum over a bounded shuffle buffer, and Kaldi nnet1's "newbob"
// learning-rate schedule (halving on held-out loss), resumable.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_TRAIN_H_
#define LIPKIT_NNET_NNET_TRAIN_H_

#include <functional>
#include <memory>
#include <string>

#include "nnet/nnet-epoch-driver.h"
#include "nnet/nnet-loss.h"
#include "nnet/nnet-nnet.h"
#include "nnet/nnet-shuffle-buffer.h"
#include "util/options-itf.h"

namespace lipkit {

/// What every trainer's SGD shares (cross-entropy, MAE, sMBR): the step
/// and the tolerance for bad data.  The defaults that differ between the
/// trainers are the constructor's arguments.
struct SgdTrainOptions {
  SgdTrainOptions(double learn_rate, double momentum, int32 length_tolerance)
      : learn_rate(learn_rate), momentum(momentum),
        length_tolerance(length_tolerance) {}
  double learn_rate;
  double momentum;
  double l2_penalty = 0.0;
  /// Largest difference in frames between features and targets; the
  /// longer one is cut.
  int32 length_tolerance;
  /// Fraction of utterances allowed to fail (bad dims, NaN, no targets)
  /// before the run is an error.
  double max_fail_frac = 0.0;
  /// `learn_rate_help` says what the learning rate multiplies; `l2_penalty`
  /// is registered (and printed) only for trainers that apply it.
  void Register(OptionsItf *opts, const char *learn_rate_help,
                bool with_l2_penalty);
  void Validate() const;
  std::string ToString() const;

 private:
  bool with_l2_penalty_ = true;
};

/// The minibatch trainers over shuffled frames (cross-entropy in
/// nnet-train-frame, MAE in nnet-regress): the SGD options, minibatch and
/// shuffle buffer.
struct FrameSgdOptions : SgdTrainOptions {
  FrameSgdOptions(double learn_rate, double momentum, int32 length_tolerance)
      : SgdTrainOptions(learn_rate, momentum, length_tolerance) {}
  int32 minibatch_size = 256;
  /// Frames held in the shuffle buffer (memory: this x the spliced dim x 4
  /// bytes, 110 MB for 32768 x 840).
  int32 randomizer_size = 32768;
  int32 randomizer_seed = 777;
  void Register(OptionsItf *opts, const char *learn_rate_help,
                bool with_l2_penalty);
  void Validate() const;
  std::string ToString() const;
};

/// Cross-entropy training (RunXentEpoch, TrainNewbob).
struct NnetTrainOptions : FrameSgdOptions {
  NnetTrainOptions() : FrameSgdOptions(0.008, 0.0, 5) {}
  void Register(OptionsItf *opts) {
    FrameSgdOptions::Register(
        opts, "Learning rate (the gradient is summed over the minibatch)",
        true);
  }
};

/// Supplies the utterances of one pass over a data set.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next utterance; false at the end.  Errors in the data that affect
  /// only this utterance are reported by returning it and letting the
  /// caller check it; I/O failures throw.
  virtual bool Next(std::string *key, MatrixF *feats, Posterior *targets) = 0;
};

/// Utterances from a feature table and a table of targets: per-frame class
/// ids (int32 vectors, e.g. ali-to-pdf output) or Kaldi posteriors.  A key
/// without targets is returned with empty targets (the caller warns).
std::unique_ptr<FrameSource> NewTableFrameSource(
    const std::string &feats_rspecifier, const std::string &targets_rspecifier,
    bool targets_are_posteriors);

/// Outcome of one pass.
struct EpochResult {
  XentStats stats;
  int32 num_done = 0, num_failed = 0;
  double seconds = 0.0;
  double FramesPerSecond() const {
    return seconds > 0 ? stats.num_frames / seconds : 0.0;
  }
};

/// Checks one training utterance: features of dim `input_dim`, finite,
/// targets present, lengths within `length_tolerance` frames, target ids in
/// [0, num_classes) with finite weights.  If not, warns naming the key and
/// the problem and returns false; else sets *frames to the usable length
/// (the shorter of the two).
bool CheckTrainingUtterance(const std::string &key, const MatrixF &feats,
                            const Posterior &targets, int32 input_dim,
                            int32 num_classes, int32 length_tolerance,
                            int32 *frames);

/// One pass over `source`: with `train`, shuffled minibatch SGD at
/// `learn_rate` (shuffle seeded by `seed`); otherwise evaluation in order.
/// The network must end in <Softmax> or <LogSoftmax>.  `expected_frames`
/// (0 if unknown) gives progress lines an ETA.  Throws if more than
/// opts.max_fail_frac of the utterances fail.
EpochResult RunXentEpoch(FrameSource *source, bool train,
                         const NnetTrainOptions &opts, double learn_rate,
                         uint32 seed, int64 expected_frames,
                         Nnet<BaseFloat> *nnet);

/// Makes the source of one pass (a new one per epoch).
typedef std::function<std::unique_ptr<FrameSource>()> FrameSourceMaker;

/// Cross-entropy as the epoch driver's objective (nnet-epoch-driver.h):
/// training passes over make_train() shuffled by randomizer_seed + epoch,
/// held-out passes over make_heldout() (may be empty: no held-out set).
class XentEpochObjective : public EpochObjective {
 public:
  XentEpochObjective(const FrameSourceMaker &make_train,
                     const FrameSourceMaker &make_heldout,
                     const NnetTrainOptions &opts)
      : make_train_(make_train), make_heldout_(make_heldout), opts_(opts) {}
  const char *Name() const override { return "loss"; }
  const char *CurveName() const override { return "loss"; }
  bool HasHeldOut() const override { return static_cast<bool>(make_heldout_); }
  EpochStats Train(int32 iter, double learn_rate, int64 expected_frames,
                   Nnet<BaseFloat> *nnet) override;
  EpochStats HeldOut(int32 iter, Nnet<BaseFloat> *nnet) override;
  std::string Details(const EpochStats &heldout) const override;

 private:
  FrameSourceMaker make_train_, make_heldout_;
  NnetTrainOptions opts_;
};

/// Trains with the newbob schedule: after each epoch the model is kept if
/// the held-out loss went down (else the epoch is rejected and the previous
/// model restored); once the relative improvement falls below
/// start_halving_impr the learning rate is multiplied by halving_factor
/// every epoch, and training stops when, while halving, it falls below
/// end_halving_impr (or after max_iters).  A rejected epoch counts as no
/// improvement.  With `make_heldout` empty, trains max_iters epochs at a
/// constant rate.  With a non-empty `dir`, models and state go there
/// (nnet.iter<N>, state, curve.tsv: one line per epoch) and a run finds and
/// resumes them.  *nnet holds the initial model and receives the best one.
/// `train_frames` (0: unknown) is the size of an epoch, for the total and
/// the time left in the first epoch's progress lines (later epochs know it).
void TrainNewbob(const FrameSourceMaker &make_train,
                 const FrameSourceMaker &make_heldout,
                 const NnetTrainOptions &opts, const NewbobOptions &newbob,
                 const std::string &dir, Nnet<BaseFloat> *nnet,
                 int64 train_frames = 0);

/// Throws if a pass used no utterance, or if more than max_fail_frac of
/// its utterances failed; `what` ("training", "held-out" or "") names the
/// pass in the message.
void CheckPassFailures(int32 num_done, int32 num_failed, double max_fail_frac,
                       const std::string &what = "");

/// Frames of the targets of the utterances of a feature script
/// (`feats_rspecifier` "scp:..."), read from the targets table (int32
/// vectors, or posteriors if `posterior_targets`) without touching the
/// features; 0 for an archive (unknown without reading it) or a targets
/// table on the standard input (it can be read only once).
int64 CountScriptTargetFrames(const std::string &feats_rspecifier,
                              const std::string &targets_rspecifier,
                              bool posterior_targets = false);

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_TRAIN_H_
