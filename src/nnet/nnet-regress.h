// nnet/nnet-regress.h -- domain adaptation of an acoustic model to
// blendshape-coefficient (BSC) regression, as in the paper: the acoustic
// model is cut at its bottleneck, what remains is frozen, and a linear
// regression head trained with mean absolute error (MAE) by minibatch SGD
// maps the bottleneck features to the BSCs.  The same code trains the
// paper's baseline, the same architecture from a random initialisation with
// every layer trained.
//
// Training runs on the inputs of the trainable part only: the frozen
// components below the lowest trainable one are fixed, so their outputs are
// computed once per utterance and cached (in memory up to a budget, the rest
// in an archive on disk), and each epoch trains on the cache.  With nothing
// frozen (random initialisation) the cache holds the input transform's
// output (normalised, spliced features).  With no cache the frozen part is
// recomputed every epoch from the tables.
//
// The network is built in nnet-regress-model.h, the data sets and the cache
// in nnet-regress-data.h; this header has the training epochs.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_REGRESS_H_
#define LIPKIT_NNET_NNET_REGRESS_H_

#include <string>

#include "nnet/nnet-loss-mae.h"
#include "nnet/nnet-nnet.h"
#include "nnet/nnet-regress-data.h"
#include "nnet/nnet-regress-model.h"
#include "nnet/nnet-train.h"

namespace lipkit {

// ---------------------------------------------------------------- training



struct MaeEpochResult {
  MaeStats stats;
  double seconds = 0.0;
  double FramesPerSecond() const {
    return seconds > 0 ? stats.num_frames / seconds : 0.0;
  }
};

/// One pass: with `train`, shuffled minibatch SGD (momentum, `learn_rate`)
/// of components [begin, end) on MAE; otherwise evaluation in order.  Targets
/// with one column more than the network's output carry frame weights in
/// that column (RegressDataOptions::frame_weights): each frame's gradient is
/// scaled by its weight over the minibatch's mean weight, in every output
/// column or only in opts.weighted_columns; the MAE reported is
/// unweighted.  Every
/// component below `begin` must be frozen or parameter-free (the pass
/// supplies their output).  `expected_frames` (0 if unknown) gives progress
/// lines an ETA.
MaeEpochResult RunMaeEpoch(const RegressPass &pass, bool train,
                           const MaeTrainOptions &opts, double learn_rate,
                           uint32 seed, int64 expected_frames, int32 begin,
                           Nnet<BaseFloat> *nnet);

/// MAE regression as the epoch driver's objective (nnet-epoch-driver.h):
/// components [begin, end) train on `train` (shuffled by randomizer_seed +
/// epoch), `heldout` (may be empty) judges them.  A resumed model must have
/// the shape and the trainable part of the one this run built.
class MaeEpochObjective : public EpochObjective {
 public:
  MaeEpochObjective(const RegressPass &train, const RegressPass &heldout,
                    const MaeTrainOptions &opts, int32 begin)
      : train_(train), heldout_(heldout), opts_(opts), begin_(begin) {}
  const char *Name() const override { return "MAE"; }
  const char *CurveName() const override { return "mae"; }
  bool HasHeldOut() const override { return static_cast<bool>(heldout_); }
  EpochStats Train(int32 iter, double learn_rate, int64 expected_frames,
                   Nnet<BaseFloat> *nnet) override;
  EpochStats HeldOut(int32 iter, Nnet<BaseFloat> *nnet) override;
  void CheckResumed(const Nnet<BaseFloat> &saved, const Nnet<BaseFloat> &built,
                    const std::string &dir) const override;

 private:
  RegressPass train_, heldout_;
  MaeTrainOptions opts_;
  int32 begin_;
};

/// Trains with Kaldi nnet1's newbob schedule on held-out MAE (EpochDriver
/// over MaeEpochObjective), as TrainNewbob() (nnet-train.h) does on
/// cross-entropy.  No held-out pass (`heldout` empty): max_iters epochs at
/// a constant rate.  With a non-empty `dir`, models (nnet.init,
/// nnet.iter<N>), the state and curve.tsv go there and a later run resumes
/// from them.  *nnet holds the initial model and receives the best one.
/// `train_frames` (0 if unknown) gives the first epoch's progress lines an
/// ETA.
void TrainMaeNewbob(const RegressPass &train, const RegressPass &heldout,
                    const MaeTrainOptions &opts, const NewbobOptions &newbob,
                    const std::string &dir, int32 begin,
                    Nnet<BaseFloat> *nnet, int64 train_frames = 0);

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_REGRESS_H_
