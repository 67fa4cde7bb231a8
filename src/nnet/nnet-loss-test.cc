// nnet/nnet-loss-test.cc -- cross-entropy with the softmax folded in,
// against finite differences of the loss in the logits; posterior I/O.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nnet/nnet-loss.h"

#include <gtest/gtest.h>

#include <sstream>

#include "base/log.h"
#include "nnet/nnet-component.h"

namespace lipkit {
namespace {

// Two frames: a hard target, and a soft one whose weights sum to 0.7 (the
// derivative is then y * 0.7 - t).
FrameTargets SoftTargets() {
  FrameTargets t;
  t.ids.resize(2, 2);
  t.weights.resize(2, 2);
  t.ids << 3, -1, 0, 2;
  t.weights << 1.0f, 0.0f, 0.5f, 0.2f;
  return t;
}

double LossOfLogits(const MatrixD &z, bool log_softmax, const FrameTargets &t) {
  MatrixD y;
  if (log_softmax) LogSoftmaxComponent<double>(z.cols(), z.cols()).Propagate(z, &y);
  else SoftmaxComponent<double>(z.cols(), z.cols()).Propagate(z, &y);
  XentStats s;
  ComputeXent(y, log_softmax, t, &s, static_cast<MatrixD *>(nullptr));
  return s.loss;
}

TEST(ComputeXent, DiffIsGradientWrtLogits) {
  for (bool log_softmax : {false, true}) {
    MatrixD z(2, 4);
    z << 0.3, -1.2, 2.0, 0.5, -0.7, 0.1, 0.4, 1.5;
    FrameTargets t = SoftTargets();
    MatrixD y, diff;
    if (log_softmax) LogSoftmaxComponent<double>(4, 4).Propagate(z, &y);
    else SoftmaxComponent<double>(4, 4).Propagate(z, &y);
    XentStats stats;
    ComputeXent(y, log_softmax, t, &stats, &diff);
    const double h = 1e-6;
    for (int32 r = 0; r < 2; r++)
      for (int32 c = 0; c < 4; c++) {
        MatrixD zp = z, zm = z;
        zp(r, c) += h;
        zm(r, c) -= h;
        double fd = (LossOfLogits(zp, log_softmax, t) -
                     LossOfLogits(zm, log_softmax, t)) / (2 * h);
        EXPECT_NEAR(diff(r, c), fd, 1e-8) << r << "," << c;
      }
    EXPECT_NEAR(stats.frames, 1.7, 1e-6);
    EXPECT_EQ(stats.num_frames, 2);
    // Frame 0: argmax y is class 2, target 3 (wrong); frame 1: argmax y is 3,
    // target 0 (wrong).
    EXPECT_EQ(stats.correct, 0.0);
  }
}

TEST(ComputeXent, CountsCorrectFramesAndRejectsBadIds) {
  MatrixF y(2, 3);
  y << 0.1f, 0.8f, 0.1f, 0.6f, 0.3f, 0.1f;
  FrameTargets t;
  t.ids.resize(2, 1);
  t.weights.setOnes(2, 1);
  t.ids << 1, 2;
  XentStats s;
  ComputeXent(y, false, t, &s, static_cast<MatrixF *>(nullptr));
  EXPECT_EQ(s.correct, 1.0);
  EXPECT_NEAR(s.loss, -std::log(0.8) - std::log(0.1), 1e-5);
  t.ids(1, 0) = 3;
  EXPECT_THROW(ComputeXent(y, false, t, &s, static_cast<MatrixF *>(nullptr)),
               Error);
}

TEST(PosteriorHolder, RoundTripBinaryAndText) {
  Posterior p = {{{3, 1.0f}}, {}, {{0, 0.25f}, {7, 0.75f}}};
  for (bool binary : {true, false}) {
    std::ostringstream os;
    PosteriorHolder::Write(os, binary, p);
    std::istringstream is(os.str());
    PosteriorHolder h;
    h.Read(is);
    EXPECT_EQ(h.Value(), p) << (binary ? "binary" : "text");
  }
  std::istringstream bad("[ 3 1.0 [ 2 ]\n");
  PosteriorHolder h;
  EXPECT_THROW(h.Read(bad), Error);
}

}  // namespace
}  // namespace lipkit
