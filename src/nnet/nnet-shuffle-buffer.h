// nnet/nnet-shuffle-buffer.h -- the bounded buffer of frames that the
// minibatch trainers (cross-entropy, MAE regression) fill, shuffle in place
// and drain in minibatches.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_SHUFFLE_BUFFER_H_
#define LIPKIT_NNET_NNET_SHUFFLE_BUFFER_H_

#include <random>

#include "nnet/nnet-loss.h"

namespace lipkit {

/// A frame is a row of `float_dim` floats (features; or regression inputs
/// and targets side by side) and, if the buffer has them, posterior targets
/// (FrameTargets rows, as wide as the widest frame added, padded with id -1
/// and weight 0).  Shuffle() permutes the frames with Fisher-Yates driven
/// by mt19937 (fully specified output, so a seed gives the same order with
/// any standard library); a frame's floats and targets move together.
class FrameShuffleBuffer {
 public:
  FrameShuffleBuffer(int32 capacity, int32 float_dim, bool posteriors,
                     uint32 seed);
  int32 NumFrames() const { return end_ - begin_; }
  bool Full() const { return NumFrames() >= capacity_; }
  /// Appends the first `num_frames` rows of `feats` (float_dim columns) and,
  /// for a buffer with posteriors, of `targets`.
  void Add(const MatrixF &feats, const Posterior *targets, int32 num_frames);
  /// Appends the rows of `left` and `right` side by side (as many rows;
  /// left.cols() + right.cols() == float_dim).
  void Add(const MatrixF &left, const MatrixF &right);
  /// Fisher-Yates over the frames held (row swaps, no second copy).
  void Shuffle();
  /// Moves min(n, NumFrames()) frames from the front: the floats into
  /// *feats, the posteriors into *targets (if the buffer has them).
  void Take(int32 n, MatrixF *feats, FrameTargets *targets);
  /// The same with the floats split at column `split`: [0, split) into
  /// *left, the rest into *right.
  void Take(int32 n, int32 split, MatrixF *left, MatrixF *right);

 private:
  /// Room for `frames` rows and posteriors `width` wide.
  void Reserve(int32 frames, int32 width);
  /// Moves the frames not yet taken to the front; returns where Add writes.
  int32 Compact();
  int32 capacity_, dim_;
  bool posteriors_;
  std::mt19937 rng_;
  MatrixF feats_;
  FrameTargets targets_;
  int32 begin_ = 0, end_ = 0;
};

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_SHUFFLE_BUFFER_H_
