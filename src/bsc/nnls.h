// bsc/nnls.h -- non-negative least squares (Lawson and Hanson's active set).
//
// Solves   min_x ||A x - b||_2   subject to   x >= 0
// by the active-set algorithm of Lawson and Hanson, "Solving Least Squares
// Problems" (1974), chapter 23, algorithm NNLS.  Eigen 3.4 as Debian ships
// it has no NNLS module, and the problems here are small (a frame of BSCs
// against a dozen viseme poses), so this is a plain, dense implementation:
// each inner step solves the unconstrained problem on the passive set P with
// a column-pivoting Householder QR of A's columns in P.
//
//   x = 0, P = {}, Z = {0..n-1}, w = A^T (b - A x)
//   while some j in Z has w_j > tol:
//     move the j in Z with the largest w_j to P
//     loop:
//       z = argmin ||A_P z_P - b||, z_Z = 0
//       if z_P > 0: x = z, break
//       alpha = min over j in P with z_j <= 0 of x_j / (x_j - z_j)
//       x += alpha (z - x); move every j in P with x_j <= 0 to Z
//     w = A^T (b - A x)
//
// At the end x satisfies the Karush-Kuhn-Tucker conditions of the problem
// (x >= 0, w <= tol where x_j = 0, w = 0 up to rounding where x_j > 0), so it
// is a global minimiser (the problem is convex; unique when A has full
// column rank).  As in Lawson and Hanson's code, a column whose entry into P
// would not give it a positive value (which rounding can cause) is set aside
// until x next changes, so the outer loop cannot cycle.
//
// Equality constraints (the viseme weights' sum-to-one) are not handled
// here: callers append them as heavily weighted rows (Lawson and Hanson,
// chapter 22, "the method of weighting"), see bsc/bsc-visemes.h.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BSC_NNLS_H_
#define LIPKIT_BSC_NNLS_H_

#include "base/types.h"
#include "matrix/matrix-common.h"

namespace lipkit {

struct NnlsOptions {
  /// Optimality tolerance on the gradient w = A^T (b - A x); <= 0 means the
  /// default 10 * eps * max(m, n) * ||A||_1 (as MATLAB's lsqnonneg).
  double tolerance = 0.0;
  /// Most inner (least-squares) steps; <= 0 means max(3 n, 30).
  int32 max_iterations = 0;
};

struct NnlsResult {
  bool converged = false;   ///< KKT conditions met within max_iterations
  int32 iterations = 0;     ///< inner least-squares steps taken
  double residual_norm = 0; ///< ||A x - b||_2 at the returned x
};

/// Minimises ||A x - b|| over x >= 0 (A is m x n, b has m entries; either
/// may be empty).  *x is resized to n.  Throws if b's size is not A's rows
/// or A or b holds a non-finite value.  Without convergence (which needs a
/// pathological problem) the last feasible iterate is returned and
/// result.converged is false.
NnlsResult Nnls(const MatrixD &A, const VectorD &b, VectorD *x,
                const NnlsOptions &opts = NnlsOptions());

}  // namespace lipkit

#endif  // LIPKIT_BSC_NNLS_H_
