// bsc/nnls.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/nnls.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/QR>

#include "base/log.h"

namespace lipkit {

namespace {

// z = the least-squares solution on the columns j with passive[j], 0 elsewhere.
void SolvePassive(const MatrixD &A, const VectorD &b,
                  const std::vector<char> &passive, VectorD *z) {
  const Eigen::Index n = A.cols();
  std::vector<Eigen::Index> cols;
  for (Eigen::Index j = 0; j < n; ++j)
    if (passive[j]) cols.push_back(j);
  Eigen::MatrixXd ap(A.rows(), static_cast<Eigen::Index>(cols.size()));
  for (size_t k = 0; k < cols.size(); ++k) ap.col(k) = A.col(cols[k]);
  Eigen::VectorXd zp = ap.colPivHouseholderQr().solve(b);
  z->setZero(n);
  for (size_t k = 0; k < cols.size(); ++k) (*z)(cols[k]) = zp(k);
}

}  // namespace

NnlsResult Nnls(const MatrixD &A, const VectorD &b, VectorD *x,
                const NnlsOptions &opts) {
  const Eigen::Index m = A.rows(), n = A.cols();
  if (b.size() != m)
    LK_ERR << "NNLS: A has " << m << " rows but b has " << b.size()
           << " entries";
  if (!A.allFinite() || !b.allFinite())
    LK_ERR << "NNLS: non-finite value in A or b";
  x->setZero(n);
  NnlsResult result;
  if (n == 0 || m == 0) {
    result.converged = true;
    result.residual_norm = b.norm();
    return result;
  }
  double tol = opts.tolerance;
  if (!(tol > 0)) {
    double norm1 = A.cwiseAbs().colwise().sum().maxCoeff();
    tol = 10 * std::numeric_limits<double>::epsilon() *
          static_cast<double>(std::max(m, n)) * norm1;
  }
  const int32 max_iter = opts.max_iterations > 0
                             ? opts.max_iterations
                             : std::max<int32>(3 * static_cast<int32>(n), 30);
  std::vector<char> passive(n, 0), aside(n, 0);
  VectorD w = A.transpose() * b, z(n);
  bool stop = false;
  while (!stop) {
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!passive[j] && !aside[j] && w(j) > tol && (best < 0 || w(j) > w(best)))
        best = j;
    if (best < 0) {
      result.converged = true;
      break;
    }
    passive[best] = 1;
    bool entered = true;
    while (true) {
      if (result.iterations >= max_iter) {
        stop = true;
        break;
      }
      ++result.iterations;
      SolvePassive(A, b, passive, &z);
      if (entered && !(z(best) > 0)) {
        // Rounding: the column would not enter with a positive value.  Set
        // it aside until x changes (x is unchanged here).
        passive[best] = 0;
        aside[best] = 1;
        break;
      }
      entered = false;
      bool all_positive = true;
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[j] && !(z(j) > 0)) all_positive = false;
      std::fill(aside.begin(), aside.end(), 0);
      if (all_positive) {
        *x = z;
        break;
      }
      // Step from x towards z as far as x stays feasible; the entries that
      // reach 0 leave P.
      double alpha = std::numeric_limits<double>::infinity();
      Eigen::Index arg = -1;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (!passive[j] || z(j) > 0) continue;
        double a = (*x)(j) / ((*x)(j) - z(j));
        if (a < alpha) {
          alpha = a;
          arg = j;
        }
      }
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[j]) (*x)(j) += alpha * (z(j) - (*x)(j));
      (*x)(arg) = 0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (passive[j] && !((*x)(j) > 0)) {
          (*x)(j) = 0;
          passive[j] = 0;
        }
      }
    }
    w = A.transpose() * (b - A * (*x));
  }
  result.residual_norm = (A * (*x) - b).norm();
  return result;
}

}  // namespace lipkit
