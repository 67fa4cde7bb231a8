// nnet/nnet-epoch-driver.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "nnet/nnet-epoch-driver.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include "base/log.h"
#include "util/file-utils.h"
#include "util/kaldi-io.h"

namespace lipkit {

void NewbobOptions::Register(OptionsItf *opts) {
  opts->Register("max-iters", &max_iters, "Maximum number of epochs");
  opts->Register("min-iters", &min_iters,
                 "Epochs run (and accepted) before stopping is allowed");
  opts->Register(
      "keep-lr-iters", &keep_lr_iters,
      "Epochs at the initial learning rate before halving may start");
  opts->Register("halving-factor", &halving_factor,
                 "Learning-rate factor per epoch once halving has started");
  opts->Register("start-halving-impr", &start_halving_impr,
                 "Relative held-out improvement below which halving starts");
  opts->Register("end-halving-impr", &end_halving_impr,
                 "Relative held-out improvement below which training stops");
}

void NewbobOptions::Validate() const {
  if (max_iters < 1) LK_ERR << "--max-iters must be >= 1";
  if (min_iters < 0 || keep_lr_iters < 0)
    LK_ERR << "--min-iters and --keep-lr-iters must be >= 0";
  if (!(halving_factor > 0 && halving_factor <= 1))
    LK_ERR << "--halving-factor must be in (0, 1], got " << halving_factor;
}

std::string NewbobOptions::ToString() const {
  std::ostringstream os;
  os << "--max-iters=" << max_iters << " --min-iters=" << min_iters
     << " --keep-lr-iters=" << keep_lr_iters << " --halving-factor="
     << halving_factor << " --start-halving-impr=" << start_halving_impr
     << " --end-halving-impr=" << end_halving_impr;
  return os.str();
}

// ------------------------------------------------------------ NewbobState

void NewbobState::Write(const std::string &filename) const {
  std::ostringstream os;
  os.precision(17);
  os << "iter " << iter << "\nlearn-rate " << learn_rate << "\nhalving "
     << (halving ? 1 : 0) << "\nloss " << loss << "\nbest-model "
     << best_model << "\ndone " << (done ? 1 : 0) << "\ntrain-frames "
     << train_frames << "\nfinished " << (finished ? 1 : 0) << "\n";
  WriteFileAtomic(filename, os.str());
}

void NewbobState::Read(const std::string &filename) {
  std::istringstream is(ReadWholeFile(filename));
  std::string k;
  int32 seen = 0;
  while (is >> k) {
    int flag = 0;
    if (k == "iter") is >> iter;
    else if (k == "learn-rate") is >> learn_rate;
    else if (k == "halving") { is >> flag; halving = flag != 0; }
    else if (k == "loss") is >> loss;
    else if (k == "best-model") is >> best_model;
    else if (k == "done") { is >> flag; done = flag != 0; }
    else if (k == "train-frames") is >> train_frames;
    // Derived from the others and the run's --max-iters; recomputed.
    else if (k == "finished") { is >> flag; seen--; }
    else LK_ERR << "Training state " << filename << ": unknown field " << k;
    if (!is) LK_ERR << "Training state " << filename << ": bad value for " << k;
    seen++;
  }
  if (seen < 7 || best_model.empty())
    LK_ERR << "Training state " << filename << " is incomplete";
}

// ----------------------------------------------------------------- newbob

void NewbobUpdate(const NewbobOptions &newbob, int32 iter, double loss_prev,
                  NewbobState *st) {
  if (iter <= newbob.keep_lr_iters) return;
  // A zero previous loss (a perfect fit) counts as no improvement.
  const double rel_impr =
      loss_prev > 0 ? (loss_prev - st->loss) / loss_prev : 0.0;
  if (st->halving && rel_impr < newbob.end_halving_impr) {
    if (iter > newbob.min_iters) {
      st->done = true;
      LK_LOG << "Relative improvement " << rel_impr << " < "
             << newbob.end_halving_impr << " while halving: finished";
    }
  } else {
    if (rel_impr < newbob.start_halving_impr) st->halving = true;
    if (st->halving) st->learn_rate *= newbob.halving_factor;
  }
}

bool NewbobJudgeEpoch(const NewbobOptions &newbob, int32 iter, const char *what,
                      double loss_new, const std::string &details,
                      NewbobState *st) {
  const double loss_prev = st->loss;
  // A diverged epoch (NaN or infinite held-out loss) is never accepted,
  // whatever --min-iters or --keep-lr-iters say.
  const bool finite = std::isfinite(loss_new);
  if (!finite)
    LK_WARN << "Epoch " << iter << " diverged: the held-out " << what << " is "
            << loss_new << "; the epoch is rejected (try a lower --learn-rate)";
  const bool accept = finite && (loss_new < loss_prev ||
                                 iter <= newbob.keep_lr_iters ||
                                 iter <= newbob.min_iters);
  LK_LOG << "Epoch " << iter << ": held-out " << what << " " << loss_new
         << details << ", " << (accept ? "accepted" : "rejected")
         << " (previous " << what << " " << loss_prev << ")";
  if (accept) {
    st->loss = loss_new;
    st->best_model = "nnet.iter" + std::to_string(iter);
  }
  st->iter = iter;
  NewbobUpdate(newbob, iter, loss_prev, st);
  return accept;
}

void CheckNoHeldoutEpoch(int32 iter, const char *what, double training_loss,
                         double learn_rate, double first_loss,
                         const Nnet<BaseFloat> *trained) {
  // Without a held-out set nothing can reject a diverged epoch, so it stops
  // the run before a model with NaNs (or one that has blown up) is written.
  if (!std::isfinite(training_loss))
    LK_ERR << "Epoch " << iter << " diverged: the training " << what
           << " is " << training_loss << " at learning rate " << learn_rate
           << "; nothing is written (try a lower --learn-rate)";
  if (first_loss > 0 && training_loss > kExplodingLossFactor * first_loss)
    LK_ERR << "Epoch " << iter << " diverged: the training " << what
           << " is " << training_loss << ", more than "
           << kExplodingLossFactor << " times the first epoch's ("
           << first_loss << ") at learning rate " << learn_rate
           << "; nothing is written (try a lower --learn-rate)";
  if (trained != nullptr) {
    Vector<BaseFloat> params;
    trained->GetParams(&params);
    if (!params.allFinite())
      LK_ERR << "Epoch " << iter << " diverged: the trained parameters "
             << "contain NaN or infinity (training " << what << " "
             << training_loss << ") at learning rate " << learn_rate
             << "; nothing is written (try a lower --learn-rate)";
  }
}

// ------------------------------------------------------------- EpochStats

void EpochStats::Write(const std::string &filename) const {
  std::ostringstream os;
  os.precision(17);
  os << "loss " << loss << "\nobjective " << objective << "\naccuracy "
     << accuracy << "\nframes " << frames << "\nseconds " << seconds << "\n";
  WriteFileAtomic(filename, os.str());
}

void EpochStats::Read(const std::string &filename) {
  std::istringstream is(ReadWholeFile(filename));
  std::string k;
  int32 seen = 0;
  while (is >> k) {
    if (k == "loss") is >> loss;
    else if (k == "objective") is >> objective;
    else if (k == "accuracy") is >> accuracy;
    else if (k == "frames") is >> frames;
    else if (k == "seconds") is >> seconds;
    else LK_ERR << "Epoch report " << filename << ": unknown field " << k;
    if (!is) LK_ERR << "Epoch report " << filename << ": bad value for " << k;
    seen++;
  }
  if (seen != 5) LK_ERR << "Epoch report " << filename << " is incomplete";
}

EpochStats CombineEpochStats(const std::vector<EpochStats> &parts) {
  EpochStats sum;
  sum.accuracy = 0.0;
  if (parts.empty()) LK_ERR << "No epoch reports to combine";
  for (const EpochStats &p : parts) {
    sum.loss += p.loss * p.frames;
    sum.objective += p.objective * p.frames;
    sum.accuracy += p.accuracy * p.frames;
    sum.frames += p.frames;
    sum.seconds = std::max(sum.seconds, p.seconds);
  }
  if (sum.frames <= 0) LK_ERR << "The epoch reports have no frames";
  // The accuracy is kept only if every part has one.
  const bool have_acc =
      std::all_of(parts.begin(), parts.end(),
                  [](const EpochStats &p) { return p.accuracy >= 0; });
  sum.loss /= sum.frames;
  sum.objective /= sum.frames;
  sum.accuracy = have_acc ? sum.accuracy / sum.frames : -1.0;
  return sum;
}

// --------------------------------------------------------- EpochObjective

std::string EpochObjective::Details(const EpochStats &) const { return ""; }

std::string EpochObjective::DescribeLoss(double loss) const {
  std::ostringstream os;
  os << Name() << " " << loss;
  return os.str();
}

void EpochObjective::CheckResumed(const Nnet<BaseFloat> &,
                                  const Nnet<BaseFloat> &,
                                  const std::string &) const {}

// ------------------------------------------------------------ EpochDriver

EpochDriverOptions NewbobSchedule(const NewbobOptions &newbob,
                                  double learn_rate, int64 train_frames) {
  EpochDriverOptions o;
  o.newbob = newbob;
  o.learn_rate = learn_rate;
  o.train_frames = train_frames;
  return o;
}

EpochDriverOptions ConstantSchedule(int32 num_iters, double learn_rate,
                                    int64 train_frames) {
  EpochDriverOptions o;
  o.schedule = LearnRateSchedule::kConstant;
  o.newbob.max_iters = num_iters;
  o.learn_rate = learn_rate;
  o.train_frames = train_frames;
  return o;
}

EpochDriver::EpochDriver(const EpochDriverOptions &opts,
                         EpochObjective *objective)
    : opts_(opts), objective_(objective),
      state_file_(opts.dir + "/state"), curve_(opts.dir + "/curve.tsv") {
  opts_.newbob.Validate();
  if (!(opts_.learn_rate >= 0)) LK_ERR << "--learn-rate must be >= 0";
}

std::string EpochDriver::CurveLine(int32 iter, double lr, const EpochStats *tr,
                                   const EpochStats *cv,
                                   const char *status) const {
  std::ostringstream os;
  auto pass = [&os](const EpochStats *s) {
    if (!s) {
      os << "-\t-";
      return;
    }
    os << s->objective << '\t';
    if (s->accuracy >= 0) os << s->accuracy;
    else os << '-';
  };
  os << iter << '\t' << lr << '\t';
  pass(tr);
  os << '\t';
  pass(cv);
  os << '\t' << status << '\t';
  if (tr) os << static_cast<int64>(tr->FramesPerSecond());
  else os << '-';
  return os.str();
}

bool EpochDriver::Done() const {
  return st_.done || st_.iter >= opts_.newbob.max_iters;
}

void EpochDriver::WriteState() {
  st_.finished = Done();
  st_.Write(state_file_);
}

void EpochDriver::Begin(Nnet<BaseFloat> *nnet) {
  const bool have_cv = objective_->HasHeldOut();
  bool resumed = false;
  if (!opts_.dir.empty()) {
    MakeDirectories(opts_.dir);
    if (FileExists(state_file_)) {
      st_.Read(state_file_);
      Nnet<BaseFloat> saved;
      saved.Read(opts_.dir + "/" + st_.best_model);
      objective_->CheckResumed(saved, *nnet, opts_.dir);
      *nnet = std::move(saved);
      resumed = true;
      LK_LOG << "Resuming after epoch " << st_.iter << " from " << opts_.dir
             << "/" << st_.best_model << ", learning rate " << st_.learn_rate;
      // 'finished' follows this run's --max-iters, not the last run's.
      WriteState();
    }
  }
  if (!resumed) {
    st_.learn_rate = opts_.learn_rate;
    EpochStats cv0;
    if (have_cv) {
      cv0 = objective_->HeldOut(0, nnet);
      st_.loss = cv0.loss;
    }
    if (!opts_.dir.empty()) {
      st_.best_model = "nnet.init";
      nnet->Write(opts_.dir + "/" + st_.best_model, true);
      const std::string n = objective_->CurveName();
      std::ofstream(curve_) << "# epoch\tlearn-rate\ttrain-" << n
                            << "\ttrain-acc%\theldout-" << n
                            << "\theldout-acc%\tstatus\tframes/s\n";
      AppendLine(curve_, CurveLine(0, st_.learn_rate, nullptr,
                                   have_cv ? &cv0 : nullptr, "initial"));
      WriteState();
    }
  }
  if (st_.train_frames == 0) st_.train_frames = opts_.train_frames;
  if (!have_cv && !Done() && opts_.schedule == LearnRateSchedule::kNewbob)
    LK_LOG << "No held-out set: training " << opts_.newbob.max_iters
           << " epochs at a constant learning rate";
}

void EpochDriver::RunEpoch(Nnet<BaseFloat> *nnet) {
  Nnet<BaseFloat> trained(*nnet);
  const EpochStats tr = objective_->Train(st_.iter + 1, st_.learn_rate,
                                          st_.train_frames, &trained);
  FinishEpoch(tr, &trained, nnet);
}

void EpochDriver::FinishEpoch(const EpochStats &train, Nnet<BaseFloat> *trained,
                              Nnet<BaseFloat> *nnet) {
  const int32 iter = st_.iter + 1;
  const bool have_cv = objective_->HasHeldOut();
  const double lr_used = st_.learn_rate;
  st_.train_frames = train.frames;
  const char *status = "trained";
  EpochStats cv;
  if (have_cv) cv = objective_->HeldOut(iter, trained);
  if (have_cv && opts_.schedule == LearnRateSchedule::kNewbob) {
    const bool accept =
        NewbobJudgeEpoch(opts_.newbob, iter, objective_->Name(), cv.loss,
                         objective_->Details(cv), &st_);
    status = accept ? "accepted" : "rejected";
    if (accept) *nnet = std::move(*trained);
  } else {
    // Kept whatever the held-out set says (constant schedule), or with
    // nothing to judge it by.
    if (have_cv) st_.loss = cv.loss;
    else {
      // The first epoch this process trains is the reference of the
      // exploding-loss check (after a resume, the first one after it).
      if (first_train_loss_ < 0) first_train_loss_ = train.loss;
      CheckNoHeldoutEpoch(iter, objective_->Name(), train.loss, lr_used,
                          first_train_loss_, trained);
    }
    *nnet = std::move(*trained);
    st_.iter = iter;
    st_.best_model = "nnet.iter" + std::to_string(iter);
  }
  if (!opts_.dir.empty()) {
    if (std::string(status) != "rejected")
      nnet->Write(opts_.dir + "/" + st_.best_model, true);
    AppendLine(curve_, CurveLine(iter, lr_used, &train,
                                 have_cv ? &cv : nullptr, status));
    WriteState();
  }
}

void EpochDriver::End() const {
  std::ostringstream os;
  os << "Training finished after " << st_.iter << " epochs";
  if (objective_->HasHeldOut())
    os << "; " << (opts_.schedule == LearnRateSchedule::kNewbob ? "best " : "")
       << "held-out " << objective_->DescribeLoss(st_.loss) << " ("
       << st_.best_model << ")";
  LK_LOG << os.str();
}

void RunEpochs(const EpochDriverOptions &opts, EpochObjective *objective,
               Nnet<BaseFloat> *nnet) {
  EpochDriver driver(opts, objective);
  driver.Begin(nnet);
  while (!driver.Done()) driver.RunEpoch(nnet);
  driver.End();
}

}  // namespace lipkit
