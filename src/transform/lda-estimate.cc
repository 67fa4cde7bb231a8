// transform/lda-estimate.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "transform/lda-estimate.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <numeric>
#include <sstream>

#include "base/log.h"
#include "matrix/kaldi-matrix.h"
#include "transform/transform-common.h"
#include "util/io-funcs.h"

namespace lipkit {

void LdaEstimateOptions::Register(OptionsItf *opts) {
  opts->Register("dim", &dim, "Dimension to project to with LDA");
  opts->Register("remove-offset", &remove_offset,
                 "If true, output an affine transform that makes the "
                 "projected data mean-zero");
  opts->Register("allow-large-dim", &allow_large_dim,
                 "If true, allow an LDA dimension larger than the number of "
                 "classes minus one (the extra directions carry no "
                 "between-class variance)");
  opts->Register("within-class-factor", &within_class_factor,
                 "Scale the within-class variance of the output to this "
                 "value (1.0: unit, the usual LDA)");
}

void LdaEstimateOptions::Validate() const {
  if (dim <= 0) LK_ERR << "--dim must be positive, got " << dim;
  if (!(within_class_factor > 0.0f))
    LK_ERR << "--within-class-factor must be positive, got "
           << within_class_factor;
}

std::string LdaEstimateOptions::ToString() const {
  std::ostringstream os;
  os << "--dim=" << dim << " --remove-offset=" << remove_offset
     << " --allow-large-dim=" << allow_large_dim
     << " --within-class-factor=" << within_class_factor;
  return os.str();
}

void LdaAccs::Init(int32 num_classes, int32 dim) {
  zero_acc_ = VectorD::Zero(num_classes);
  first_acc_ = MatrixD::Zero(num_classes, dim);
  total_second_acc_ = MatrixD::Zero(dim, dim);
}

void LdaAccs::Accumulate(const MatrixF &feats, int32 class_id,
                         const VectorF *weights) {
  LK_ASSERT(class_id >= 0 && class_id < NumClasses());
  LK_ASSERT(feats.cols() == Dim());
  const MatrixD x = feats.cast<double>();
  if (weights == nullptr) {
    zero_acc_(class_id) += static_cast<double>(x.rows());
    first_acc_.row(class_id) += x.colwise().sum();
    total_second_acc_.noalias() += x.transpose() * x;
  } else {
    LK_ASSERT(weights->size() == feats.rows());
    const VectorD w = weights->cast<double>();
    zero_acc_(class_id) += w.sum();
    first_acc_.row(class_id) += w.transpose() * x;
    total_second_acc_.noalias() += x.transpose() * w.asDiagonal() * x;
  }
}

void LdaAccs::Add(const LdaAccs &other) {
  if (other.NumClasses() != NumClasses() || other.Dim() != Dim())
    LK_ERR << "Cannot add LDA statistics of " << other.NumClasses()
           << " classes x dimension " << other.Dim() << " to "
           << NumClasses() << " x " << Dim();
  zero_acc_ += other.zero_acc_;
  first_acc_ += other.first_acc_;
  total_second_acc_ += other.total_second_acc_;
}

void LdaAccs::GetStats(MatrixD *total_covar, MatrixD *between_covar,
                       VectorD *total_mean, double *count) const {
  const double n = zero_acc_.sum();
  *count = n;
  *total_mean = first_acc_.colwise().sum().transpose() / n;
  *total_covar = total_second_acc_ / n - *total_mean * total_mean->transpose();
  *between_covar = MatrixD::Zero(Dim(), Dim());
  for (int32 c = 0; c < NumClasses(); ++c) {
    if (zero_acc_(c) == 0.0) continue;
    const VectorD mean_c = first_acc_.row(c).transpose() / zero_acc_(c);
    *between_covar += (zero_acc_(c) / n) * mean_c * mean_c.transpose();
  }
  *between_covar -= *total_mean * total_mean->transpose();
}

void LdaAccs::Estimate(const LdaEstimateOptions &opts, MatrixF *m,
                       MatrixF *full, VectorD *eigenvalues) const {
  opts.Validate();
  const int32 dim = Dim();
  if (dim == 0 || !(TotalCount() > 0.0))
    LK_ERR << "No frames in the LDA statistics";
  if (opts.dim > dim)
    LK_ERR << "--dim=" << opts.dim << " is larger than the feature dimension "
           << dim;
  const int32 used_classes =
      static_cast<int32>((zero_acc_.array() > 0.0).count());
  if (opts.dim >= used_classes && !opts.allow_large_dim)
    LK_ERR << "--dim=" << opts.dim << " but only " << used_classes
           << " classes have frames: the between-class covariance has rank "
              "at most " << used_classes - 1
           << " (use a smaller --dim or --allow-large-dim=true)";
  double count;
  MatrixD total_covar, bc_covar;
  VectorD total_mean;
  GetStats(&total_covar, &bc_covar, &total_mean, &count);
  MatrixD wc_covar = total_covar - bc_covar;
  wc_covar = 0.5 * (wc_covar + wc_covar.transpose());
  Eigen::LLT<MatrixD> llt(wc_covar);
  if (llt.info() != Eigen::Success) {
    // As Kaldi: a singular within-class covariance (e.g. a constant
    // dimension) is smoothed rather than refused.
    const double smooth = 1.0e-03 * wc_covar.trace() / dim;
    LK_LOG << "Cholesky of the within-class covariance failed (not positive "
              "definite); adding " << smooth << " to its diagonal";
    wc_covar.diagonal().array() += smooth;
    llt.compute(wc_covar);
    if (llt.info() != Eigen::Success)
      LK_ERR << "The within-class covariance is not positive definite even "
                "after smoothing";
  }
  // C^{-1} with wc = C C^T; C^{-1} wc C^{-T} = I.
  const MatrixD c_inv = llt.matrixL().solve(MatrixD::Identity(dim, dim));
  MatrixD b_white = c_inv * bc_covar * c_inv.transpose();
  b_white = 0.5 * (b_white + b_white.transpose());
  Eigen::SelfAdjointEigenSolver<MatrixD> eig(b_white);
  if (eig.info() != Eigen::Success)
    LK_ERR << "Eigendecomposition of the between-class covariance failed";
  // Eigen sorts ascending; LDA wants the largest first.
  VectorD s(dim);
  MatrixD u(dim, dim);
  for (int32 i = 0; i < dim; ++i) {
    s(i) = eig.eigenvalues()(dim - 1 - i);
    u.col(i) = eig.eigenvectors().col(dim - 1 - i);
  }
  MatrixD lda = u.transpose() * c_inv;
  if (opts.within_class_factor != 1.0f) {
    for (int32 i = 0; i < dim; ++i) {
      const double old_var = 1.0 + s(i),
                   new_var = opts.within_class_factor + s(i);
      lda.row(i) *= std::sqrt(new_var / old_var);
    }
  }
  auto finish = [&](int32 rows, MatrixF *out) {
    if (!opts.remove_offset) {
      *out = lda.topRows(rows).cast<float>();
      return;
    }
    out->resize(rows, dim + 1);
    out->leftCols(dim) = lda.topRows(rows).cast<float>();
    out->col(dim) = (-(lda.topRows(rows) * total_mean)).cast<float>();
  };
  finish(opts.dim, m);
  if (full != nullptr) finish(dim, full);
  if (eigenvalues != nullptr) *eigenvalues = s;
}

namespace {
MatrixD WithinScatter(const VectorD &zero, const MatrixD &first,
                      const MatrixD &second, double sign) {
  MatrixD s = second;
  for (Eigen::Index c = 0; c < zero.size(); ++c)
    if (zero(c) != 0.0)
      s += (sign / zero(c)) * first.row(c).transpose() * first.row(c);
  return s;
}
}  // namespace

void LdaAccs::Write(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "<LDAACCS>");
  WriteToken(os, binary, "<VECSIZE>");
  WriteBasicType(os, binary, Dim());
  WriteToken(os, binary, "<NUMCLASSES>");
  WriteBasicType(os, binary, NumClasses());
  WriteToken(os, binary, "<ZERO_ACCS>");
  WriteKaldiVector(os, binary, zero_acc_);
  WriteToken(os, binary, "<FIRST_ACCS>");
  WriteKaldiMatrix(os, binary, first_acc_);
  WriteToken(os, binary, "<SECOND_ACCS>");
  // The within-class scatter is small next to the total's mean part, so
  // storing it loses less precision when files are summed.
  WritePackedSymmetric(
      os, binary,
      WithinScatter(zero_acc_, first_acc_, total_second_acc_, -1.0));
  WriteToken(os, binary, "</LDAACCS>");
}

void LdaAccs::Read(std::istream &is, bool binary, bool add) {
  int32 dim, num_classes;
  ExpectToken(is, binary, "<LDAACCS>");
  ExpectToken(is, binary, "<VECSIZE>");
  ReadBasicType(is, binary, &dim);
  ExpectToken(is, binary, "<NUMCLASSES>");
  ReadBasicType(is, binary, &num_classes);
  if (dim <= 0 || num_classes <= 0)
    LK_ERR << "LDA statistics with dimension " << dim << " and "
           << num_classes << " classes";
  if (add && (NumClasses() != 0 || Dim() != 0)) {
    if (num_classes != NumClasses() || dim != Dim())
      LK_ERR << "LDA statistics do not match: " << num_classes
             << " classes x dimension " << dim << ", earlier files had "
             << NumClasses() << " x " << Dim();
  } else {
    Init(num_classes, dim);
  }
  VectorD zero;
  MatrixD first, second;
  ExpectToken(is, binary, "<ZERO_ACCS>");
  ReadKaldiVector(is, binary, &zero);
  ExpectToken(is, binary, "<FIRST_ACCS>");
  ReadKaldiMatrix(is, binary, &first);
  ExpectToken(is, binary, "<SECOND_ACCS>");
  ReadPackedSymmetric(is, binary, &second);
  ExpectToken(is, binary, "</LDAACCS>");
  if (zero.size() != num_classes || first.rows() != num_classes ||
      first.cols() != dim || second.rows() != dim || second.cols() != dim)
    LK_ERR << "LDA statistics have inconsistent sizes: header " << num_classes
           << " x " << dim << ", counts " << zero.size() << ", sums "
           << first.rows() << " x " << first.cols() << ", scatter "
           << second.rows() << " x " << second.cols();
  zero_acc_ += zero;
  first_acc_ += first;
  total_second_acc_ += WithinScatter(zero, first, second, 1.0);
}

}  // namespace lipkit
