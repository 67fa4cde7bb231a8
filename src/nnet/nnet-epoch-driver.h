// nnet/nnet-epoch-driver.h -- the training schedule shared by every trainer
// (cross-entropy, MAE regression, sMBR): epochs over an objective, resume
// from a state file, per-epoch checkpoints, one curve.tsv format, the
// accept/reject verdict and the learning rate (Kaldi nnet1's "newbob"
// halving on the held-out loss, or constant).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_EPOCH_DRIVER_H_
#define LIPKIT_NNET_NNET_EPOCH_DRIVER_H_

#include <string>
#include <vector>

#include "nnet/nnet-nnet.h"
#include "util/options-itf.h"

namespace lipkit {

/// Kaldi nnet1's train_scheduler.sh, as options.  max_iters also bounds the
/// constant schedule.
struct NewbobOptions {
  int32 max_iters = 20;
  int32 min_iters = 0;
  int32 keep_lr_iters = 0;
  double halving_factor = 0.5;
  double start_halving_impr = 0.01;
  double end_halving_impr = 0.001;
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// Where training stands; written to <dir>/state after every epoch so that a
/// killed run resumes from the last epoch.
struct NewbobState {
  int32 iter = 0;           ///< epochs finished
  double learn_rate = 0.0;  ///< for the next epoch
  bool halving = false;
  double loss = 0.0;       ///< held-out loss of the accepted model
  std::string best_model;  ///< file name (inside the dir) of that model
  bool done = false;       ///< the schedule has ended (newbob's verdict)
  int64 train_frames = 0;  ///< frames of one training pass (for ETA)
  /// Written, not read: done, or iter reached the run's maximum; what a
  /// script driving the epochs one at a time (EpochDriver::FinishEpoch)
  /// loops on.
  bool finished = false;
  void Write(const std::string &filename) const;
  void Read(const std::string &filename);
};

/// The newbob learning-rate step after epoch `iter` has been judged (st->loss
/// holds the accepted held-out loss, `loss_prev` the one before the epoch):
/// starts halving once the relative improvement drops below
/// start_halving_impr, and sets st->done when, while halving, it drops below
/// end_halving_impr (after min_iters).
void NewbobUpdate(const NewbobOptions &newbob, int32 iter, double loss_prev,
                  NewbobState *st);

/// Newbob's verdict on epoch `iter` from its held-out `what` ("loss",
/// "MAE"): accepted if finite and below the best so far (or within
/// --keep-lr-iters / --min-iters); logs it (`details` follows the loss),
/// records it in *st (best loss and model name, iteration) and applies the
/// learning-rate schedule.  The caller keeps the trained model if accepted.
bool NewbobJudgeEpoch(const NewbobOptions &newbob, int32 iter, const char *what,
                      double loss_new, const std::string &details,
                      NewbobState *st);

/// A training loss more than this many times the first epoch's is taken as
/// divergence (without a held-out set; see CheckNoHeldoutEpoch()).
constexpr double kExplodingLossFactor = 1000.0;

/// For a run without a held-out set: throws if an epoch's training loss
/// (`what`: "loss", "MAE") is not finite, or is more than
/// kExplodingLossFactor times `first_loss` (the first epoch's; <= 0: no
/// reference), or if the trained model (if not null) has a NaN or infinite
/// parameter, as nothing else would stop the diverged model from being kept
/// and written.
void CheckNoHeldoutEpoch(int32 iter, const char *what, double training_loss,
                         double learn_rate, double first_loss = -1.0,
                         const Nnet<BaseFloat> *trained = nullptr);

/// What one pass reports: the figures of a curve.tsv line, and the loss the
/// schedule minimises.
struct EpochStats {
  double loss = 0.0;       ///< minimised by the schedule (lower is better)
  double objective = 0.0;  ///< the objective as the curve shows it
  double accuracy = -1.0;  ///< frame accuracy in %; < 0: none
  int64 frames = 0;
  double seconds = 0.0;
  double FramesPerSecond() const {
    return seconds > 0 ? frames / seconds : 0.0;
  }
  /// The report of a one-epoch run ("key value" lines), for the step that
  /// judges the epoch (FinishEpoch()).
  void Write(const std::string &filename) const;
  void Read(const std::string &filename);
};

/// The reports of data-parallel jobs of one epoch as one: loss, objective
/// and accuracy weighted by frames, frames summed, the slowest job's time.
/// Throws if `parts` is empty or has no frames.
EpochStats CombineEpochStats(const std::vector<EpochStats> &parts);

/// A training objective as the driver sees it: a training pass, a held-out
/// pass, and its name.
class EpochObjective {
 public:
  virtual ~EpochObjective() = default;
  /// For log lines, e.g. "loss", "MAE".
  virtual const char *Name() const = 0;
  virtual bool HasHeldOut() const = 0;
  /// The training pass of epoch `iter` (1-based: seeds may depend on it) at
  /// `learn_rate`; `expected_frames` (0: unknown) gives progress lines an
  /// ETA.  Logs its summary line.
  virtual EpochStats Train(int32 iter, double learn_rate, int64 expected_frames,
                           Nnet<BaseFloat> *nnet) = 0;
  /// The held-out pass of the model after epoch `iter` (0: the initial
  /// model).  Only called if HasHeldOut().
  virtual EpochStats HeldOut(int32 iter, Nnet<BaseFloat> *nnet) = 0;
  /// The curve header's name of the objective ("loss", "mae", "smbr%").
  virtual const char *CurveName() const = 0;
  /// Appended to the verdict's log line (e.g. ", frame accuracy 61%").
  virtual std::string Details(const EpochStats &heldout) const;
  /// A held-out loss in words, for the summary line (default: Name() and
  /// the loss).
  virtual std::string DescribeLoss(double loss) const;
  /// Throws if a model read back on resume from `dir` does not fit the one
  /// this run built.  Default: no check.
  virtual void CheckResumed(const Nnet<BaseFloat> &saved,
                            const Nnet<BaseFloat> &built,
                            const std::string &dir) const;
};

/// How the learning rate moves between epochs.
enum class LearnRateSchedule {
  kNewbob,    ///< keep an epoch only if the held-out loss fell; halve
  kConstant,  ///< keep every epoch, max_iters epochs (sequence training)
};

struct EpochDriverOptions {
  LearnRateSchedule schedule = LearnRateSchedule::kNewbob;
  NewbobOptions newbob;
  double learn_rate = 0.0;  ///< of the first epoch
  /// Checkpoint directory (nnet.init, nnet.iter<N>, state, curve.tsv);
  /// empty: none, no resume.
  std::string dir;
  /// Frames of one training pass (0: unknown), for the first epoch's
  /// progress lines; later epochs know it.
  int64 train_frames = 0;
};

/// The newbob schedule of `newbob` from `learn_rate` (no directory).
EpochDriverOptions NewbobSchedule(const NewbobOptions &newbob,
                                  double learn_rate, int64 train_frames = 0);

/// The constant schedule: `num_iters` epochs at `learn_rate`.
EpochDriverOptions ConstantSchedule(int32 num_iters, double learn_rate,
                                    int64 train_frames = 0);

/// Runs the epochs of one training.  With a held-out set and the newbob
/// schedule, an epoch is kept if the held-out loss went down (else it is
/// rejected and the previous model stays); halving starts once the relative
/// improvement falls below start_halving_impr and training stops when,
/// while halving, it falls below end_halving_impr, or after max_iters.
/// Without a held-out set, or with the constant schedule, every epoch is
/// kept (a diverged one without a held-out set stops the run) and the rate
/// stays.  With a directory, a run finds the state there and resumes.
class EpochDriver {
 public:
  /// `objective` is not owned and must outlive the driver.
  EpochDriver(const EpochDriverOptions &opts, EpochObjective *objective);
  /// Resumes from the state in the directory (*nnet gets its model), or
  /// starts: held-out pass of *nnet, nnet.init, the curve's header and
  /// epoch 0, the state.
  void Begin(Nnet<BaseFloat> *nnet);
  /// True once the schedule has ended.
  bool Done() const;
  /// Trains the next epoch from *nnet and finishes it; *nnet becomes the
  /// model kept.
  void RunEpoch(Nnet<BaseFloat> *nnet);
  /// Finishes the next epoch, whose model `trained` was trained elsewhere
  /// (data-parallel jobs, averaged) from *nnet with training statistics
  /// `train`: held-out pass, verdict, checkpoint, curve line, state.  *nnet
  /// becomes the model kept.
  void FinishEpoch(const EpochStats &train, Nnet<BaseFloat> *trained,
                   Nnet<BaseFloat> *nnet);
  /// Logs the summary line.
  void End() const;
  const NewbobState &State() const { return st_; }

 private:
  std::string CurveLine(int32 iter, double lr, const EpochStats *tr,
                        const EpochStats *cv, const char *status) const;
  void WriteState();
  EpochDriverOptions opts_;
  EpochObjective *objective_;
  NewbobState st_;
  std::string state_file_, curve_;
  double first_train_loss_ = -1.0;  // < 0: no epoch trained yet
};

/// Begin(), RunEpoch() until Done(), End(): *nnet holds the initial model
/// and receives the one kept.
void RunEpochs(const EpochDriverOptions &opts, EpochObjective *objective,
               Nnet<BaseFloat> *nnet);

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_EPOCH_DRIVER_H_
