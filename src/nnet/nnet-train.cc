// nnet/nnet-train.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nnet/nnet-train.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "base/log.h"
#include "base/timer.h"
#include "matrix/table-types.h"
#include "util/file-utils.h"
#include "util/kaldi-io.h"
#include "util/kaldi-table.h"
#include "util/table-types.h"

namespace lipkit {

void SgdTrainOptions::Register(OptionsItf *opts, const char *learn_rate_help,
                               bool with_l2_penalty) {
  with_l2_penalty_ = with_l2_penalty;
  opts->Register("learn-rate", &learn_rate, learn_rate_help);
  opts->Register("momentum", &momentum, "Momentum, in [0, 1)");
  if (with_l2_penalty)
    opts->Register("l2-penalty", &l2_penalty, "L2 penalty per frame (weights)");
  opts->Register("length-tolerance", &length_tolerance,
                 "Allowed difference in frames between features and targets "
                 "(the longer is cut)");
  opts->Register("max-fail-frac", &max_fail_frac,
                 "Fraction of utterances allowed to fail in a pass");
}

void SgdTrainOptions::Validate() const {
  if (!(learn_rate >= 0)) LK_ERR << "--learn-rate must be >= 0";
  if (!(momentum >= 0 && momentum < 1))
    LK_ERR << "--momentum must be in [0, 1), got " << momentum;
  if (!(l2_penalty >= 0)) LK_ERR << "--l2-penalty must be >= 0";
  if (length_tolerance < 0) LK_ERR << "--length-tolerance must be >= 0";
  if (!(max_fail_frac >= 0 && max_fail_frac <= 1))
    LK_ERR << "--max-fail-frac must be in [0, 1]";
}

std::string SgdTrainOptions::ToString() const {
  std::ostringstream os;
  os << "--learn-rate=" << learn_rate << " --momentum=" << momentum;
  if (with_l2_penalty_) os << " --l2-penalty=" << l2_penalty;
  os << " --length-tolerance=" << length_tolerance
     << " --max-fail-frac=" << max_fail_frac;
  return os.str();
}

void FrameSgdOptions::Register(OptionsItf *opts, const char *learn_rate_help,
                               bool with_l2_penalty) {
  opts->Register("minibatch-size", &minibatch_size,
                 "Frames per minibatch (one SGD step)");
  opts->Register("randomizer-size", &randomizer_size,
                 "Frames held in the shuffle buffer");
  opts->Register("randomizer-seed", &randomizer_seed,
                 "Seed of the shuffle (epoch N uses seed + N)");
  SgdTrainOptions::Register(opts, learn_rate_help, with_l2_penalty);
}

void FrameSgdOptions::Validate() const {
  if (minibatch_size <= 0)
    LK_ERR << "--minibatch-size must be > 0, got " << minibatch_size;
  if (randomizer_size < minibatch_size)
    LK_ERR << "--randomizer-size (" << randomizer_size
           << ") must be >= --minibatch-size (" << minibatch_size << ")";
  SgdTrainOptions::Validate();
}

std::string FrameSgdOptions::ToString() const {
  std::ostringstream os;
  os << "--minibatch-size=" << minibatch_size << " --randomizer-size="
     << randomizer_size << " --randomizer-seed=" << randomizer_seed << " "
     << SgdTrainOptions::ToString();
  return os.str();
}

// ------------------------------------------------------- TableFrameSource

namespace {

class TableFrameSource : public FrameSource {
 public:
  TableFrameSource(const std::string &feats, const std::string &targets,
                   bool posteriors)
      : feats_(feats), posteriors_(posteriors) {
    if (posteriors) post_.reset(new RandomAccessTableReader<PosteriorHolder>(targets));
    else ali_.reset(new RandomAccessInt32VectorReader(targets));
  }
  bool Next(std::string *key, MatrixF *feats, Posterior *targets) override {
    if (feats_.Done()) return false;
    *key = feats_.Key();
    *feats = feats_.Value();
    targets->clear();
    if (posteriors_) {
      if (post_->HasKey(*key)) *targets = post_->Value(*key);
    } else if (ali_->HasKey(*key)) {
      AlignmentToPosterior(ali_->Value(*key), targets);
    }
    feats_.Next();
    return true;
  }

 private:
  SequentialBaseFloatMatrixReader feats_;
  bool posteriors_;
  std::unique_ptr<RandomAccessInt32VectorReader> ali_;
  std::unique_ptr<RandomAccessTableReader<PosteriorHolder>> post_;
};

}  // namespace

std::unique_ptr<FrameSource> NewTableFrameSource(
    const std::string &feats_rspecifier, const std::string &targets_rspecifier,
    bool targets_are_posteriors) {
  return std::unique_ptr<FrameSource>(new TableFrameSource(
      feats_rspecifier, targets_rspecifier, targets_are_posteriors));
}

// ------------------------------------------------------------ RunXentEpoch

bool CheckTrainingUtterance(const std::string &key, const MatrixF &feats,
                            const Posterior &targets, int32 input_dim,
                            int32 num_classes, int32 length_tolerance,
                            int32 *frames) {
  const int32 num_feats = feats.rows(), num_targets = targets.size();
  if (feats.cols() != input_dim) {
    LK_WARN << "Utterance " << key << ": features have dim " << feats.cols()
            << ", the model expects " << input_dim;
    return false;
  }
  if (!feats.allFinite()) {
    LK_WARN << "Utterance " << key << ": features contain NaN or infinity";
    return false;
  }
  if (targets.empty()) {
    LK_WARN << "Utterance " << key << ": no targets";
    return false;
  }
  if (std::abs(num_feats - num_targets) > length_tolerance) {
    LK_WARN << "Utterance " << key << ": " << num_feats
            << " feature frames but " << num_targets
            << " target frames (--length-tolerance=" << length_tolerance << ")";
    return false;
  }
  *frames = std::min(num_feats, num_targets);
  for (int32 t = 0; t < *frames; t++)
    for (const auto &p : targets[t])
      if (p.first < 0 || p.first >= num_classes || !std::isfinite(p.second)) {
        LK_WARN << "Utterance " << key << ": frame " << t << " has target "
                << p.first << " (weight " << p.second << "), the model has "
                << num_classes << " outputs";
        return false;
      }
  return true;
}

EpochResult RunXentEpoch(FrameSource *source, bool train,
                         const NnetTrainOptions &opts, double learn_rate,
                         uint32 seed, int64 expected_frames,
                         Nnet<BaseFloat> *nnet) {
  Timer timer;
  const int32 n = nnet->NumComponents();
  if (n == 0) LK_ERR << "The network is empty";
  const std::string last = nnet->GetComponent(n - 1).Type();
  const bool log_output = (last == "<LogSoftmax>");
  if (!log_output && last != "<Softmax>")
    LK_ERR << "Cross-entropy training needs a network ending in <Softmax> or "
           << "<LogSoftmax>, this one ends in " << last;
  const int32 begin = nnet->FrameLocalBegin();
  if (begin >= n)
    LK_ERR << "The network has no frame-local components to train";
  const int32 num_classes = nnet->OutputDim(), mb = opts.minibatch_size;
  SgdOptions sgd;
  sgd.learn_rate = learn_rate;
  sgd.momentum = opts.momentum;
  sgd.l2_penalty = opts.l2_penalty;

  if (train) nnet->ResetMomentum();
  FrameShuffleBuffer buffer(train ? opts.randomizer_size : mb,
                            nnet->DimAt(begin), true, seed);
  ProgressLogger progress(train ? "training frames" : "held-out frames",
                          expected_frames);
  EpochResult res;
  MatrixF feats, x, batch, out, diff;
  FrameTargets batch_targets;
  Posterior targets;
  std::string key;

  auto run_batch = [&](int32 count) {
    buffer.Take(count, &batch, &batch_targets);
    if (train) {
      const MatrixF &y = nnet->Propagate(batch, begin);
      ComputeXent(y, log_output, batch_targets, &res.stats, &diff);
      nnet->Backprop(diff, n - 1, sgd);
    } else {
      nnet->Feedforward(batch, &out, begin);
      ComputeXent(out, log_output, batch_targets, &res.stats,
                  static_cast<MatrixF *>(nullptr));
    }
    progress.Update(res.stats.num_frames);
  };

  while (source->Next(&key, &feats, &targets)) {
    int32 frames = 0;
    if (!CheckTrainingUtterance(key, feats, targets, nnet->InputDim(),
                                num_classes, opts.length_tolerance, &frames)) {
      res.num_failed++;
      continue;
    }
    nnet->Feedforward(feats, &x, 0, begin);
    buffer.Add(x, &targets, frames);
    res.num_done++;
    if (!train || buffer.Full()) {
      if (train) buffer.Shuffle();
      while (buffer.NumFrames() >= mb) run_batch(mb);
    }
  }
  if (train) buffer.Shuffle();
  while (buffer.NumFrames() > 0) run_batch(mb);
  res.seconds = timer.Elapsed();

  CheckPassFailures(res.num_done, res.num_failed, opts.max_fail_frac);
  return res;
}

int64 CountScriptTargetFrames(const std::string &feats_rspecifier,
                              const std::string &targets_rspecifier,
                              bool posterior_targets) {
  std::string scp, targets_name;
  RspecifierOptions ropts;
  if (ClassifyRspecifier(feats_rspecifier, &scp, &ropts) !=
      RspecifierType::kScript)
    return 0;
  if (ClassifyRspecifier(targets_rspecifier, &targets_name, &ropts) ==
          RspecifierType::kNone ||
      targets_name == "-" || targets_name.empty())
    return 0;
  std::vector<ScriptEntry> entries;
  ReadScriptFile(scp, &entries);
  std::set<std::string> keys;
  for (const ScriptEntry &e : entries) keys.insert(e.key);
  int64 frames = 0;
  if (posterior_targets) {
    for (SequentialTableReader<PosteriorHolder> reader(targets_rspecifier);
         !reader.Done(); reader.Next())
      if (keys.count(reader.Key())) frames += reader.Value().size();
  } else {
    for (SequentialInt32VectorReader reader(targets_rspecifier);
         !reader.Done(); reader.Next())
      if (keys.count(reader.Key())) frames += reader.Value().size();
  }
  return frames;
}

// ----------------------------------------------------- XentEpochObjective

namespace {

EpochStats XentEpochStats(const EpochResult &r) {
  EpochStats s;
  s.loss = s.objective = r.stats.AvgLoss();
  s.accuracy = 100 * r.stats.Accuracy();
  s.frames = r.stats.num_frames;
  s.seconds = r.seconds;
  return s;
}

}  // namespace

EpochStats XentEpochObjective::Train(int32 iter, double learn_rate,
                                     int64 expected_frames,
                                     Nnet<BaseFloat> *nnet) {
  std::unique_ptr<FrameSource> src = make_train_();
  const EpochResult tr =
      RunXentEpoch(src.get(), true, opts_, learn_rate,
                   opts_.randomizer_seed + iter, expected_frames, nnet);
  LK_LOG << "Epoch " << iter << ": training loss " << tr.stats.AvgLoss()
         << ", frame accuracy " << 100 * tr.stats.Accuracy() << "%, "
         << tr.stats.num_frames << " frames in " << tr.seconds << " s ("
         << static_cast<int64>(tr.FramesPerSecond())
         << " frames/s), learning rate " << learn_rate;
  return XentEpochStats(tr);
}

EpochStats XentEpochObjective::HeldOut(int32 iter, Nnet<BaseFloat> *nnet) {
  std::unique_ptr<FrameSource> src = make_heldout_();
  const EpochResult cv = RunXentEpoch(src.get(), false, opts_, 0.0, 0, 0, nnet);
  if (iter == 0)
    LK_LOG << "Epoch 0 (initial model): held-out loss " << cv.stats.AvgLoss()
           << ", frame accuracy " << 100 * cv.stats.Accuracy() << "% over "
           << cv.stats.num_frames << " frames";
  return XentEpochStats(cv);
}

std::string XentEpochObjective::Details(const EpochStats &heldout) const {
  std::ostringstream os;
  os << ", frame accuracy " << heldout.accuracy << "%";
  return os.str();
}

void TrainNewbob(const FrameSourceMaker &make_train,
                 const FrameSourceMaker &make_heldout,
                 const NnetTrainOptions &opts, const NewbobOptions &newbob,
                 const std::string &dir, Nnet<BaseFloat> *nnet,
                 int64 train_frames) {
  opts.Validate();
  XentEpochObjective objective(make_train, make_heldout, opts);
  EpochDriverOptions driver =
      NewbobSchedule(newbob, opts.learn_rate, train_frames);
  driver.dir = dir;
  RunEpochs(driver, &objective, nnet);
}

void CheckPassFailures(int32 num_done, int32 num_failed, double max_fail_frac,
                       const std::string &what) {
  const std::string pass = what.empty() ? "" : what + " ";
  if (num_done == 0)
    LK_ERR << "No usable " << pass << "utterances (" << num_failed
           << " failed)";
  if (num_failed > max_fail_frac * (num_done + num_failed))
    LK_ERR << num_failed << " of " << num_done + num_failed << " " << pass
           << "utterances failed (--max-fail-frac=" << max_fail_frac << ")";
}

}  // namespace lipkit
