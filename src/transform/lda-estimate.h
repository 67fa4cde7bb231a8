// transform/lda-estimate.h -- linear discriminant analysis from per-class
// statistics (Kaldi's LdaEstimate): the within-class covariance is made
// unit by its Cholesky factor, then the top eigenvectors of the between-class
// covariance in that space are the projection.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_TRANSFORM_LDA_ESTIMATE_H_
#define LIPKIT_TRANSFORM_LDA_ESTIMATE_H_

#include <istream>
#include <ostream>
#include <string>

#include "base/types.h"
#include "matrix/matrix-common.h"
#include "util/options-itf.h"

namespace lipkit {

struct LdaEstimateOptions {
  int32 dim = 40;               ///< output dimension
  bool remove_offset = false;   ///< append -M mean: output D' x (D + 1)
  bool allow_large_dim = false; ///< allow dim >= number of classes
  float within_class_factor = 1.0f;  ///< within-class variance in the output
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// Per-class counts and sums, and the total scatter sum w x x^T, in double.
class LdaAccs {
 public:
  LdaAccs() {}
  LdaAccs(int32 num_classes, int32 dim) { Init(num_classes, dim); }
  void Init(int32 num_classes, int32 dim);
  int32 NumClasses() const { return static_cast<int32>(zero_acc_.size()); }
  int32 Dim() const { return static_cast<int32>(first_acc_.cols()); }

  /// Adds the rows of feats (T x Dim) to class_id, row t with weight
  /// weights(t) (or 1 if weights is null).
  void Accumulate(const MatrixF &feats, int32 class_id,
                  const VectorF *weights);
  void Add(const LdaAccs &other);
  double TotalCount() const { return zero_acc_.sum(); }

  /// Total covariance, between-class covariance (both per frame) and the
  /// global mean.  Classes without frames are left out.
  void GetStats(MatrixD *total_covar, MatrixD *between_covar,
                VectorD *total_mean, double *count) const;

  /// The LDA projection opts.dim x Dim (x (Dim + 1) with remove_offset);
  /// *full (if not null) the full Dim x Dim (+1) matrix; *eigenvalues (if
  /// not null) all eigenvalues in descending order.  Throws with an
  /// explanation when there are no frames or dim is too large.
  void Estimate(const LdaEstimateOptions &opts, MatrixF *m, MatrixF *full,
                VectorD *eigenvalues) const;

  /// Kaldi's <LDAACCS> token layout; the second-order block holds the
  /// within-class scatter (total minus the class means' part) as Kaldi
  /// stores it (packed symmetric), in double precision; Kaldi reads these
  /// files and lipkit reads Kaldi's (float) ones.  With add, sums into this
  /// (sizes must agree; throws naming both).
  void Read(std::istream &is, bool binary, bool add);
  void Write(std::ostream &os, bool binary) const;

 private:
  VectorD zero_acc_;
  MatrixD first_acc_;         // NumClasses x Dim
  MatrixD total_second_acc_;  // Dim x Dim
};

}  // namespace lipkit

#endif  // LIPKIT_TRANSFORM_LDA_ESTIMATE_H_
