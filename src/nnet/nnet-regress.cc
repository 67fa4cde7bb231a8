// nnet/nnet-regress.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nnet/nnet-regress.h"

#include <algorithm>
#include <memory>

#include "base/log.h"
#include "base/timer.h"

namespace lipkit {

// ------------------------------------------------------------- training

MaeEpochResult RunMaeEpoch(const RegressPass &pass, bool train,
                           const MaeTrainOptions &opts, double learn_rate,
                           uint32 seed, int64 expected_frames, int32 begin,
                           Nnet<BaseFloat> *nnet) {
  Timer timer;
  const int32 n = nnet->NumComponents(), mb = opts.minibatch_size;
  LK_ASSERT(begin >= nnet->FrameLocalBegin() && begin < n);
  SgdOptions sgd;
  sgd.learn_rate = learn_rate;
  sgd.momentum = opts.momentum;
  if (train) nnet->ResetMomentum();
  std::unique_ptr<FrameShuffleBuffer> buffer;
  const int32 input_dim = nnet->DimAt(begin);
  ProgressLogger progress(train ? "training frames" : "held-out frames",
                          expected_frames);
  MaeEpochResult res;
  MatrixF x, t, out, diff;
  const int32 out_dim = nnet->OutputDim();
  VectorF w;
  auto run_batch = [&](int32 count) {
    buffer->Take(count, input_dim, &x, &t);
    // Frame weights ride in a last target column (RegressDataOptions).
    const bool weighted = t.cols() == out_dim + 1;
    if (weighted) {
      w = t.col(out_dim);
      t.conservativeResize(Eigen::NoChange, out_dim);
    }
    if (train) {
      const MatrixF &y = nnet->Propagate(x, begin);
      ComputeMae(y, t, &res.stats, &diff);
      if (weighted) {
        // Each frame's gradient times its weight over the minibatch's mean
        // weight (all zero: no step).
        const double sum = w.cast<double>().sum();
        const float scale = sum > 0 ? static_cast<float>(w.size() / sum) : 0.0f;
        if (opts.weighted_columns.empty()) {
          diff.array().colwise() *= w.array() * scale;
        } else {
          for (int32 c : opts.weighted_columns)
            diff.col(c).array() *= w.array() * scale;
        }
      }
      nnet->Backprop(diff, n, sgd);
    } else {
      nnet->Feedforward(x, &out, begin);
      ComputeMae(out, t, &res.stats, static_cast<MatrixF *>(nullptr));
    }
    progress.Update(res.stats.num_frames);
  };
  for (int32 c : opts.weighted_columns)
    if (c < 0 || c >= out_dim)
      LK_ERR << "Weighted column " << c << " is not an output column (the "
             << "network has " << out_dim << ")";
  pass(train ? seed : 0, [&](const MatrixF &inputs, const MatrixF &targets) {
    if (inputs.cols() != nnet->DimAt(begin))
      LK_ERR << "Training inputs have dim " << inputs.cols()
             << ", component " << begin << " expects " << nnet->DimAt(begin);
    if (targets.cols() != nnet->OutputDim() &&
        !(train && targets.cols() == nnet->OutputDim() + 1))
      LK_ERR << "Targets have " << targets.cols() << " columns, the network "
             << "outputs " << nnet->OutputDim();
    if (!buffer)
      buffer.reset(new FrameShuffleBuffer(train ? opts.randomizer_size : mb,
                                          inputs.cols() + targets.cols(), false,
                                          seed));
    buffer->Add(inputs, targets);
    if (!train || buffer->Full()) {
      if (train) buffer->Shuffle();
      while (buffer->NumFrames() >= mb) run_batch(mb);
    }
  });
  if (!buffer) LK_ERR << "No frames in the pass";
  if (train) buffer->Shuffle();
  while (buffer->NumFrames() > 0) run_batch(mb);
  res.seconds = timer.Elapsed();
  return res;
}

namespace {

EpochStats MaeEpochStats(const MaeEpochResult &r) {
  EpochStats s;
  s.loss = s.objective = r.stats.Mae();
  s.frames = r.stats.num_frames;
  s.seconds = r.seconds;
  return s;
}

}  // namespace

EpochStats MaeEpochObjective::Train(int32 iter, double learn_rate,
                                    int64 expected_frames,
                                    Nnet<BaseFloat> *nnet) {
  const MaeEpochResult tr =
      RunMaeEpoch(train_, true, opts_, learn_rate, opts_.randomizer_seed + iter,
                  expected_frames, begin_, nnet);
  LK_LOG << "Epoch " << iter << ": training MAE " << tr.stats.Mae() << ", "
         << tr.stats.num_frames << " frames in " << tr.seconds << " s ("
         << static_cast<int64>(tr.FramesPerSecond())
         << " frames/s), learning rate " << learn_rate;
  return MaeEpochStats(tr);
}

EpochStats MaeEpochObjective::HeldOut(int32 iter, Nnet<BaseFloat> *nnet) {
  const MaeEpochResult cv =
      RunMaeEpoch(heldout_, false, opts_, 0.0, 0, 0, begin_, nnet);
  if (iter == 0)
    LK_LOG << "Epoch 0 (initial model): held-out MAE " << cv.stats.Mae()
           << " over " << cv.stats.num_frames << " frames";
  return MaeEpochStats(cv);
}

void MaeEpochObjective::CheckResumed(const Nnet<BaseFloat> &saved,
                                     const Nnet<BaseFloat> &built,
                                     const std::string &dir) const {
  if (saved.NumComponents() != built.NumComponents() ||
      saved.InputDim() != built.InputDim() ||
      saved.OutputDim() != built.OutputDim() ||
      FirstTrainable(saved) != FirstTrainable(built))
    LK_ERR << "Cannot resume from " << dir << ": its model ("
           << saved.NumComponents() << " components, " << saved.InputDim()
           << " -> " << saved.OutputDim() << ") is not the one this run builds ("
           << built.NumComponents() << " components, " << built.InputDim()
           << " -> " << built.OutputDim() << "); use a new --checkpoint-dir";
}

void TrainMaeNewbob(const RegressPass &train, const RegressPass &heldout,
                    const MaeTrainOptions &opts, const NewbobOptions &newbob,
                    const std::string &dir, int32 begin,
                    Nnet<BaseFloat> *nnet, int64 train_frames) {
  opts.Validate();
  MaeEpochObjective objective(train, heldout, opts, begin);
  EpochDriverOptions driver =
      NewbobSchedule(newbob, opts.learn_rate, train_frames);
  driver.dir = dir;
  RunEpochs(driver, &objective, nnet);
}

}  // namespace lipkit
