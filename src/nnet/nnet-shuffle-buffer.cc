// nnet/nnet-shuffle-buffer.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "nnet/nnet-shuffle-buffer.h"

#include <algorithm>
#include <cstring>

#include "base/log.h"

namespace lipkit {

FrameShuffleBuffer::FrameShuffleBuffer(int32 capacity, int32 float_dim,
                                       bool posteriors, uint32 seed)
    : capacity_(capacity),
      dim_(float_dim),
      posteriors_(posteriors),
      rng_(seed) {
  Reserve(capacity, 1);
}

void FrameShuffleBuffer::Reserve(int32 frames, int32 width) {
  const int32 rows = feats_.rows(), cols = targets_.ids.cols();
  if (frames <= rows && (!posteriors_ || width <= cols)) return;
  const int32 new_rows = std::max(frames, rows < frames ? 2 * rows : rows);
  feats_.conservativeResize(new_rows, dim_);
  if (!posteriors_) return;
  const int32 new_cols = std::max(width, cols);
  targets_.ids.conservativeResize(new_rows, new_cols);
  targets_.weights.conservativeResize(new_rows, new_cols);
  if (new_cols > cols) {
    targets_.ids.rightCols(new_cols - cols).setConstant(-1);
    targets_.weights.rightCols(new_cols - cols).setZero();
  }
}

int32 FrameShuffleBuffer::Compact() {
  if (begin_ > 0) {
    // Rows are contiguous: one move per matrix.
    const size_t n = NumFrames(), b = begin_;
    std::memmove(feats_.data(), feats_.data() + b * dim_,
                 sizeof(BaseFloat) * n * dim_);
    if (posteriors_) {
      const size_t w = targets_.ids.cols();
      std::memmove(targets_.ids.data(), targets_.ids.data() + b * w,
                   sizeof(int32) * n * w);
      std::memmove(targets_.weights.data(), targets_.weights.data() + b * w,
                   sizeof(BaseFloat) * n * w);
    }
    begin_ = 0;
    end_ = n;
  }
  return end_;
}

void FrameShuffleBuffer::Add(const MatrixF &feats, const Posterior *targets,
                             int32 num_frames) {
  LK_ASSERT(feats.cols() == dim_ && feats.rows() >= num_frames &&
            (targets != nullptr) == posteriors_);
  LK_ASSERT(!targets || static_cast<int32>(targets->size()) >= num_frames);
  const int32 at = Compact();
  size_t width = 1;
  for (int32 t = 0; targets && t < num_frames; t++)
    width = std::max(width, (*targets)[t].size());
  Reserve(at + num_frames, width);
  feats_.middleRows(at, num_frames) = feats.topRows(num_frames);
  if (targets) {
    const int32 w = targets_.ids.cols();
    for (int32 t = 0; t < num_frames; t++) {
      const auto &frame = (*targets)[t];
      for (int32 k = 0; k < w; k++) {
        const bool have = k < static_cast<int32>(frame.size());
        targets_.ids(at + t, k) = have ? frame[k].first : -1;
        targets_.weights(at + t, k) = have ? frame[k].second : 0.0f;
      }
    }
  }
  end_ += num_frames;
}

void FrameShuffleBuffer::Add(const MatrixF &left, const MatrixF &right) {
  LK_ASSERT(!posteriors_ && left.cols() + right.cols() == dim_ &&
            left.rows() == right.rows());
  const int32 at = Compact(), add = left.rows();
  Reserve(at + add, 1);
  feats_.block(at, 0, add, left.cols()) = left;
  feats_.block(at, left.cols(), add, right.cols()) = right;
  end_ += add;
}

void FrameShuffleBuffer::Shuffle() {
  // The bias of % is < 1e-5 for the sizes used.
  for (int32 i = NumFrames() - 1; i > 0; i--) {
    const int32 j = static_cast<int32>(rng_() % static_cast<uint32>(i + 1));
    if (i == j) continue;
    feats_.row(begin_ + i).swap(feats_.row(begin_ + j));
    if (posteriors_) {
      targets_.ids.row(begin_ + i).swap(targets_.ids.row(begin_ + j));
      targets_.weights.row(begin_ + i).swap(targets_.weights.row(begin_ + j));
    }
  }
}

void FrameShuffleBuffer::Take(int32 n, MatrixF *feats, FrameTargets *targets) {
  n = std::min(n, NumFrames());
  *feats = feats_.middleRows(begin_, n);
  if (posteriors_ && targets) {
    targets->ids = targets_.ids.middleRows(begin_, n);
    targets->weights = targets_.weights.middleRows(begin_, n);
  }
  begin_ += n;
  if (begin_ == end_) begin_ = end_ = 0;
}

void FrameShuffleBuffer::Take(int32 n, int32 split, MatrixF *left,
                              MatrixF *right) {
  LK_ASSERT(split >= 0 && split <= dim_);
  n = std::min(n, NumFrames());
  *left = feats_.block(begin_, 0, n, split);
  *right = feats_.block(begin_, split, n, dim_ - split);
  begin_ += n;
  if (begin_ == end_) begin_ = end_ = 0;
}

}  // namespace lipkit
