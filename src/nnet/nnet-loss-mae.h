// nnet/nnet-loss-mae.h -- the mean-absolute-error objective of regression
// training (the paper's loss for the blendshape-coefficient head).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_LOSS_MAE_H_
#define LIPKIT_NNET_NNET_LOSS_MAE_H_

#include "base/types.h"
#include "matrix/matrix-common.h"

namespace lipkit {

/// Accumulated mean-absolute-error statistics.
struct MaeStats {
  double abs_error = 0.0;  ///< sum over frames and columns of |y - t|
  int64 num_frames = 0;    ///< rows seen
  int64 num_values = 0;    ///< rows x columns seen
  void Add(const MaeStats &o) {
    abs_error += o.abs_error;
    num_frames += o.num_frames;
    num_values += o.num_values;
  }
  /// The MAE over every value seen (0 if none), the figure of the paper's
  /// Table 2.
  double Mae() const { return num_values > 0 ? abs_error / num_values : 0.0; }
};

/// Mean absolute error of `output` against `targets` (both num_frames x
/// dim): L = sum |y - t| / N with N = num_frames * dim, the minibatch's MAE,
/// which is returned and added to *stats (if non-null).  If `diff` is
/// non-null it receives (resized) dL/dy = sign(y - t) / N, with 0 where
/// y == t (a subgradient at the kink).  Because the gradient is that of the
/// mean, the learning rate does not scale with the minibatch size (unlike
/// cross-entropy training, whose gradient is summed over frames).  Sums run
/// in double.  Throws if the shapes differ.
template <typename Real>
double ComputeMae(const Matrix<Real> &output, const Matrix<Real> &targets,
                  MaeStats *stats, Matrix<Real> *diff);

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_LOSS_MAE_H_
