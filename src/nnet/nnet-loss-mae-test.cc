// nnet/nnet-loss-mae-test.cc -- the MAE objective: values, the subgradient
// against finite differences away from the kinks.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "nnet/nnet-loss-mae.h"

#include <gtest/gtest.h>

#include <cmath>

#include "base/log.h"
#include "nnet/nnet-math.h"

namespace lipkit {
namespace {

TEST(ComputeMae, HandComputedValueAndSign) {
  MatrixD y(2, 3), t(2, 3), diff;
  y << 1, 2, 3, 0, 0, -1;
  t << 0, 2, 5, 1, 0.5, -1;
  MaeStats stats;
  // |1| + 0 + |-2| + |-1| + |-0.5| + 0 = 4.5 over 6 values.
  EXPECT_NEAR(ComputeMae(y, t, &stats, &diff), 0.75, 1e-15);
  EXPECT_NEAR(stats.abs_error, 4.5, 1e-15);
  EXPECT_EQ(stats.num_frames, 2);
  EXPECT_EQ(stats.num_values, 6);
  EXPECT_NEAR(stats.Mae(), 0.75, 1e-15);
  MatrixD expected(2, 3);
  expected << 1, 0, -1, -1, -1, 0;
  expected /= 6.0;
  EXPECT_LT((diff - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ComputeMae, StatsAccumulateOverBatches) {
  MatrixF y = MatrixF::Constant(4, 2, 1.0f), t = MatrixF::Zero(4, 2);
  MatrixF y2 = MatrixF::Constant(1, 2, 3.0f), t2 = MatrixF::Zero(1, 2);
  MaeStats stats;
  ComputeMae(y, t, &stats, static_cast<MatrixF *>(nullptr));
  ComputeMae(y2, t2, &stats, static_cast<MatrixF *>(nullptr));
  // (8 * 1 + 2 * 3) / 10 values.
  EXPECT_NEAR(stats.Mae(), 1.4, 1e-7);
  EXPECT_EQ(stats.num_frames, 5);
}

TEST(ComputeMae, GradientMatchesFiniteDifferencesAwayFromKinks) {
  GaussRandom rng(11);
  const int32 rows = 7, cols = 5;
  MatrixD y(rows, cols), t(rows, cols), diff;
  for (int32 r = 0; r < rows; r++)
    for (int32 c = 0; c < cols; c++) {
      y(r, c) = rng.Next();
      t(r, c) = rng.Next();
      // Keep every residual at least 1e-3 from the kink at 0.
      if (std::abs(y(r, c) - t(r, c)) < 1e-3) t(r, c) += 0.01;
    }
  ComputeMae(y, t, static_cast<MaeStats *>(nullptr), &diff);
  const double eps = 1e-6;
  for (int32 r = 0; r < rows; r++)
    for (int32 c = 0; c < cols; c++) {
      MatrixD yp = y, ym = y;
      yp(r, c) += eps;
      ym(r, c) -= eps;
      const double numeric =
          (ComputeMae(yp, t, static_cast<MaeStats *>(nullptr),
                      static_cast<MatrixD *>(nullptr)) -
           ComputeMae(ym, t, static_cast<MaeStats *>(nullptr),
                      static_cast<MatrixD *>(nullptr))) /
          (2 * eps);
      // The loss is linear between kinks: central differences are exact up
      // to rounding (about 1e-16 / eps).
      EXPECT_NEAR(diff(r, c), numeric, 1e-8) << "at " << r << "," << c;
    }
}

TEST(ComputeMae, SubgradientIsZeroAtTheKink) {
  MatrixF y(1, 2), t(1, 2), diff;
  y << 0.25f, 0.5f;
  t << 0.25f, 0.0f;
  ComputeMae(y, t, static_cast<MaeStats *>(nullptr), &diff);
  EXPECT_EQ(diff(0, 0), 0.0f);
  EXPECT_EQ(diff(0, 1), 0.5f);
}

TEST(ComputeMae, ShapeMismatchThrows) {
  MatrixF y(2, 3), t(2, 4);
  y.setZero();
  t.setZero();
  EXPECT_THROW(ComputeMae(y, t, static_cast<MaeStats *>(nullptr),
                          static_cast<MatrixF *>(nullptr)),
               Error);
}

}  // namespace
}  // namespace lipkit
