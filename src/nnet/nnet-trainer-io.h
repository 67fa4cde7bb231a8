// nnet/nnet-trainer-io.h -- what the trainer binaries (nnet-train-frame,
// nnet-regress, nnet-train-smbr) share besides their objective: held-out
// tables, checkpoint directory, threads, model format, and the ways a run
// can go: every epoch of the schedule, one epoch (a data-parallel job), or
// one step of the schedule (the verdict on an epoch such jobs trained).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_TRAINER_IO_H_
#define LIPKIT_NNET_NNET_TRAINER_IO_H_

#include <string>

#include "nnet/nnet-epoch-driver.h"
#include "util/options-itf.h"

namespace lipkit {

struct TrainerIoOptions {
  /// Held-out tables (both or neither).
  std::string cv_feats, cv_targets;
  /// Per-epoch models, state and curve.tsv; an existing state is resumed.
  std::string checkpoint_dir;
  int32 num_threads = 1;
  bool binary = true;
  /// Train one epoch from <model-in> (no held-out pass, no schedule; the
  /// shuffle of epoch 1) and write it to <model-out>.
  bool one_epoch = false;
  /// With one_epoch: where the epoch's figures go (EpochStats::Write()).
  std::string epoch_report;
  /// One step of the schedule in checkpoint_dir: start (epoch 0) or resume
  /// it, and with epoch_model finish the next epoch; <model-out> gets the
  /// model kept.
  bool schedule_step = false;
  /// With schedule_step: the next epoch's model, trained elsewhere (the
  /// average of one_epoch jobs), and the jobs' reports (comma-separated).
  std::string epoch_model, epoch_reports;

  /// `cv_targets_help` says what the held-out targets are; with
  /// `epoch_modes` the one-epoch and schedule-step options are registered
  /// too (for trainers that start from a given model).
  void Register(OptionsItf *opts, const char *cv_targets_help,
                bool epoch_modes);
  void Validate() const;
  std::string ToString() const;
  bool HaveHeldOut() const { return !cv_feats.empty(); }
};

/// Runs what `io` asks for with `objective` on *nnet (the initial model in,
/// the model to write out): the whole schedule (RunEpochs()); one epoch
/// (io.one_epoch: epoch 1 at driver.learn_rate, its report written if
/// asked); or one schedule step (io.schedule_step).  driver.dir is taken
/// from io.checkpoint_dir.
void RunTrainer(const TrainerIoOptions &io, EpochDriverOptions driver,
                EpochObjective *objective, Nnet<BaseFloat> *nnet);

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_TRAINER_IO_H_
