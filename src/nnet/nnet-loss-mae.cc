// nnet/nnet-loss-mae.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "nnet/nnet-loss-mae.h"

#include "base/log.h"

namespace lipkit {

template <typename Real>
double ComputeMae(const Matrix<Real> &output, const Matrix<Real> &targets,
                  MaeStats *stats, Matrix<Real> *diff) {
  if (output.rows() != targets.rows() || output.cols() != targets.cols())
    LK_ERR << "MAE: the output is " << output.rows() << " x " << output.cols()
           << " but the targets are " << targets.rows() << " x "
           << targets.cols();
  const int64 n = static_cast<int64>(output.rows()) * output.cols();
  if (diff) diff->resize(output.rows(), output.cols());
  double sum = 0.0;
  const Real inv_n = n > 0 ? static_cast<Real>(1.0 / n) : Real(0);
  for (Eigen::Index r = 0; r < output.rows(); r++) {
    const Real *y = output.row(r).data(), *t = targets.row(r).data();
    Real *d = diff ? diff->row(r).data() : nullptr;
    double row_sum = 0.0;
    for (Eigen::Index c = 0; c < output.cols(); c++) {
      const Real e = y[c] - t[c];
      row_sum += e < 0 ? -static_cast<double>(e) : static_cast<double>(e);
      if (d) d[c] = e > 0 ? inv_n : (e < 0 ? -inv_n : Real(0));
    }
    sum += row_sum;
  }
  if (stats) {
    stats->abs_error += sum;
    stats->num_frames += output.rows();
    stats->num_values += n;
  }
  return n > 0 ? sum / n : 0.0;
}

template double ComputeMae(const Matrix<float> &, const Matrix<float> &,
                           MaeStats *, Matrix<float> *);
template double ComputeMae(const Matrix<double> &, const Matrix<double> &,
                           MaeStats *, Matrix<double> *);

}  // namespace lipkit
