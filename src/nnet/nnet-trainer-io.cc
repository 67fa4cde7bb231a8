// nnet/nnet-trainer-io.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "nnet/nnet-trainer-io.h"

#include <sstream>
#include <utility>
#include <vector>

#include "base/log.h"
#include "util/text-utils.h"

namespace lipkit {

void TrainerIoOptions::Register(OptionsItf *opts, const char *cv_targets_help,
                                bool epoch_modes) {
  opts->Register("cv-feats", &cv_feats, "Held-out feature rspecifier");
  opts->Register("cv-targets", &cv_targets, cv_targets_help);
  opts->Register("checkpoint-dir", &checkpoint_dir,
                 "Directory for per-epoch models, state and curve.tsv; an "
                 "existing state there is resumed");
  opts->Register("binary", &binary, "Write the model in binary");
  opts->Register("num-threads", &num_threads,
                 "Threads for the network's arithmetic (OpenBLAS itself runs "
                 "single-threaded)");
  if (!epoch_modes) return;
  opts->Register("one-epoch", &one_epoch,
                 "Train one epoch from <model-in> at --learn-rate (no "
                 "held-out pass, no schedule): a data-parallel job");
  opts->Register("epoch-report", &epoch_report,
                 "With --one-epoch: file for the epoch's loss, accuracy and "
                 "frames (what --epoch-reports reads)");
  opts->Register("schedule-step", &schedule_step,
                 "One step of the schedule in --checkpoint-dir: start or "
                 "resume it and, with --epoch-model, judge the next epoch; "
                 "<model-out> gets the model kept and the state says what "
                 "to train next ('finished 1' when done)");
  opts->Register("epoch-model", &epoch_model,
                 "With --schedule-step: the next epoch's model as the jobs "
                 "trained it (averaged)");
  opts->Register("epoch-reports", &epoch_reports,
                 "With --epoch-model: the jobs' --epoch-report files, "
                 "comma-separated");
}

void TrainerIoOptions::Validate() const {
  if (cv_feats.empty() != cv_targets.empty())
    LK_ERR << "--cv-feats and --cv-targets go together";
  if (num_threads < 1) LK_ERR << "--num-threads must be >= 1";
  if (one_epoch && schedule_step)
    LK_ERR << "Give --one-epoch or --schedule-step, not both";
  if (one_epoch && (!checkpoint_dir.empty() || HaveHeldOut()))
    LK_ERR << "--one-epoch trains one epoch only: no --checkpoint-dir, no "
           << "--cv-feats";
  if (!epoch_report.empty() && !one_epoch)
    LK_ERR << "--epoch-report needs --one-epoch";
  if (schedule_step && checkpoint_dir.empty())
    LK_ERR << "--schedule-step needs --checkpoint-dir";
  if (!epoch_model.empty() && !schedule_step)
    LK_ERR << "--epoch-model needs --schedule-step";
  if (epoch_model.empty() != epoch_reports.empty())
    LK_ERR << "--epoch-model and --epoch-reports go together";
}

std::string TrainerIoOptions::ToString() const {
  std::ostringstream os;
  os << "--cv-feats=" << cv_feats << " --cv-targets=" << cv_targets
     << " --checkpoint-dir=" << checkpoint_dir
     << " --binary=" << (binary ? "true" : "false")
     << " --num-threads=" << num_threads;
  if (one_epoch) os << " --one-epoch=true --epoch-report=" << epoch_report;
  if (schedule_step)
    os << " --schedule-step=true --epoch-model=" << epoch_model
       << " --epoch-reports=" << epoch_reports;
  return os.str();
}

void RunTrainer(const TrainerIoOptions &io, EpochDriverOptions driver,
                EpochObjective *objective, Nnet<BaseFloat> *nnet) {
  io.Validate();
  driver.dir = io.checkpoint_dir;
  if (io.one_epoch) {
    const EpochStats tr =
        objective->Train(1, driver.learn_rate, driver.train_frames, nnet);
    if (!io.epoch_report.empty()) tr.Write(io.epoch_report);
    return;
  }
  if (!io.schedule_step) {
    RunEpochs(driver, objective, nnet);
    return;
  }
  EpochDriver step(driver, objective);
  step.Begin(nnet);
  if (!io.epoch_model.empty()) {
    if (step.Done())
      LK_ERR << "The schedule in " << io.checkpoint_dir
             << " has finished (epoch " << step.State().iter
             << "); no epoch to judge";
    std::vector<std::string> files;
    SplitStringToVector(io.epoch_reports, ",", true, &files);
    std::vector<EpochStats> parts(files.size());
    for (size_t i = 0; i < files.size(); i++) parts[i].Read(files[i]);
    const EpochStats tr = CombineEpochStats(parts);
    Nnet<BaseFloat> trained;
    trained.Read(io.epoch_model);
    LK_LOG << "Epoch " << step.State().iter + 1 << ": training "
           << objective->Name() << " " << tr.objective << " over " << tr.frames
           << " frames of " << parts.size() << " jobs, learning rate "
           << step.State().learn_rate;
    step.FinishEpoch(tr, &trained, nnet);
  }
  if (step.Done()) step.End();
}

}  // namespace lipkit
