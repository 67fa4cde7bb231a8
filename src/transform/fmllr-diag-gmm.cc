// transform/fmllr-diag-gmm.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "transform/fmllr-diag-gmm.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <sstream>

#include "base/log.h"

namespace lipkit {

void FmllrOptions::Register(OptionsItf *opts) {
  opts->Register("fmllr-update-type", &update_type,
                 "Update type for fMLLR (\"full\"|\"diag\"|\"offset\"|\"none\")");
  opts->Register("fmllr-min-count", &min_count,
                 "Minimum count (frames) to estimate an fMLLR transform; "
                 "below it the identity [I 0] is written");
  opts->Register("fmllr-num-iters", &num_iters,
                 "Number of iterations of the row-by-row fMLLR update");
}

void FmllrOptions::Validate() const {
  if (update_type != "full" && update_type != "diag" &&
      update_type != "offset" && update_type != "none")
    LK_ERR << "--fmllr-update-type=" << update_type
           << ": must be one of full, diag, offset, none";
  if (num_iters < 0)
    LK_ERR << "--fmllr-num-iters must be >= 0, got " << num_iters;
  if (!(min_count >= 0.0f))
    LK_ERR << "--fmllr-min-count must be >= 0, got " << min_count;
}

std::string FmllrOptions::ToString() const {
  std::ostringstream os;
  os << "--fmllr-update-type=" << update_type
     << " --fmllr-min-count=" << min_count
     << " --fmllr-num-iters=" << num_iters;
  return os.str();
}

void FmllrDiagGmmAccs::Init(int32 dim) {
  beta_ = 0.0;
  K_ = MatrixD::Zero(dim, dim + 1);
  G_.assign(dim, MatrixD::Zero(dim + 1, dim + 1));
}

double FmllrDiagGmmAccs::AccumulateFromGmm(const DiagGmm &gmm,
                                           const MatrixF &feats,
                                           const VectorF *weights) {
  VectorF loglikes;
  MatrixF post;
  gmm.ComponentPosteriors(feats, &loglikes, &post);
  double tot;
  if (weights != nullptr) {
    LK_ASSERT(weights->size() == feats.rows());
    post = weights->asDiagonal() * post;
    tot = weights->cast<double>().dot(loglikes.cast<double>());
  } else {
    tot = loglikes.cast<double>().sum();
  }
  AccumulateFromPosteriors(gmm, feats, post);
  return tot;
}

void FmllrDiagGmmAccs::AccumulateFromPosteriors(const DiagGmm &gmm,
                                                const MatrixF &feats,
                                                const MatrixF &posteriors) {
  const int32 dim = Dim();
  LK_ASSERT(gmm.Dim() == dim && feats.cols() == dim);
  LK_ASSERT(posteriors.rows() == feats.rows() &&
            posteriors.cols() == gmm.NumGauss());
  const Eigen::Index num_frames = feats.rows();
  if (num_frames == 0) return;
  MatrixD means, vars;
  gmm.GetMeans(&means);
  gmm.GetVars(&vars);
  const MatrixD inv_vars = vars.cwiseInverse();
  const MatrixD means_invvars = means.cwiseProduct(inv_vars);
  const MatrixD post = posteriors.cast<double>();
  beta_ += post.sum();
  // Per frame: a_t = sum_m gamma_tm mu_m / var_m, b_t = sum_m gamma_tm / var_m.
  const MatrixD a = post * means_invvars;  // T x D
  const MatrixD b = post * inv_vars;       // T x D
  MatrixD xplus(num_frames, dim + 1);
  xplus.leftCols(dim) = feats.cast<double>();
  xplus.col(dim).setOnes();
  K_.noalias() += a.transpose() * xplus;
  // G_i = sum_t b_ti x+_t x+_t^T for every i at once: the frames' outer
  // products as rows, one product with b^T.
  const Eigen::Index e = dim + 1;
  MatrixD outer(num_frames, e * e);
  for (Eigen::Index t = 0; t < num_frames; ++t)
    for (Eigen::Index j = 0; j < e; ++j)
      outer.block(t, j * e, 1, e) = xplus(t, j) * xplus.row(t);
  const MatrixD g_all = b.transpose() * outer;  // D x (D+1)^2
  for (int32 i = 0; i < dim; ++i)
    for (Eigen::Index j = 0; j < e; ++j)
      G_[i].row(j) += g_all.block(i, j * e, 1, e);
}

double FmllrAuxf(double beta, const MatrixD &K, const std::vector<MatrixD> &G,
                 const MatrixD &w) {
  const Eigen::Index dim = w.rows();
  double objf = beta * std::log(std::abs(w.leftCols(dim).determinant()));
  objf += (w.array() * K.array()).sum();
  for (Eigen::Index i = 0; i < dim; ++i)
    objf -= 0.5 * w.row(i).dot(G[i] * w.row(i).transpose());
  return objf;
}

double ComputeFmllrFull(double beta, const MatrixD &K,
                        const std::vector<MatrixD> &G, int32 num_iters,
                        MatrixD *w, std::vector<double> *objf_per_iter) {
  const int32 dim = static_cast<int32>(G.size());
  LK_ASSERT(w->rows() == dim && w->cols() == dim + 1);
  std::vector<Eigen::LDLT<MatrixD>> g_fact(dim);
  for (int32 i = 0; i < dim; ++i) {
    g_fact[i].compute(G[i]);
    // A zero or tiny pivot (e.g. a constant feature dimension) would give
    // infinite rows; refuse rather than write NaNs.
    if (g_fact[i].info() != Eigen::Success || !g_fact[i].isPositive() ||
        !(g_fact[i].rcond() > 1.0e-12))
      LK_ERR << "fMLLR: G_" << i << " is singular (too little data, or a "
                "constant feature dimension?)";
  }
  const MatrixD start = *w;
  MatrixD cur = *w;
  const double objf_start = FmllrAuxf(beta, K, G, cur);
  if (objf_per_iter) objf_per_iter->assign(1, objf_start);
  for (int32 iter = 0; iter < num_iters; ++iter) {
    for (int32 i = 0; i < dim; ++i) {
      // The cofactor row is det(A) times row i of A^{-T}; the scale drops
      // out of the quadratic (alpha absorbs it), so A^{-T} is used as is.
      const MatrixD inv_t =
          cur.leftCols(dim).partialPivLu().inverse().transpose();
      VectorD cof = VectorD::Zero(dim + 1);
      cof.head(dim) = inv_t.row(i).transpose();
      const VectorD k = K.row(i).transpose();
      const VectorD ginv_cof = g_fact[i].solve(cof);
      const double e1 = ginv_cof.dot(cof), e2 = ginv_cof.dot(k);
      const double discr = std::sqrt(e2 * e2 + 4.0 * e1 * beta);
      const double alpha1 = (-e2 + discr) / (2.0 * e1),
                   alpha2 = (-e2 - discr) / (2.0 * e1);
      const double auxf1 = beta * std::log(std::abs(alpha1 * e1 + e2)) -
                           0.5 * alpha1 * alpha1 * e1,
                   auxf2 = beta * std::log(std::abs(alpha2 * e1 + e2)) -
                           0.5 * alpha2 * alpha2 * e1;
      const double alpha = auxf1 > auxf2 ? alpha1 : alpha2;
      cur.row(i) = g_fact[i].solve(alpha * cof + k).transpose();
    }
    if (objf_per_iter) objf_per_iter->push_back(FmllrAuxf(beta, K, G, cur));
  }
  if (!cur.allFinite())
    LK_ERR << "fMLLR: the row update gave non-finite values";
  const double objf_end = FmllrAuxf(beta, K, G, cur);
  const double impr = objf_end - objf_start;
  if (impr < 0.0 && std::abs(impr) > 1.0e-06 * std::abs(objf_start)) {
    LK_WARN << "Not applying the fMLLR update: the auxiliary function fell "
               "from " << objf_start << " to " << objf_end;
    *w = start;
    return 0.0;
  }
  *w = cur;
  return impr;
}

double ComputeFmllrDiagonal(double beta, const MatrixD &K,
                            const std::vector<MatrixD> &G, MatrixD *w) {
  const int32 dim = static_cast<int32>(G.size());
  LK_ASSERT(w->rows() == dim && w->cols() == dim + 1);
  if (!w->leftCols(dim).isDiagonal())
    LK_ERR << "Diagonal fMLLR needs a diagonal starting transform";
  const double before = FmllrAuxf(beta, K, G, *w);
  for (int32 i = 0; i < dim; ++i) {
    // Row i has only a scale s = w(i, i) and an offset o = w(i, dim): with o
    // solved for given s, s > 0 is the root of a s^2 + b s + beta = 0.
    const double k_ii = K(i, i), k_id = K(i, dim), g_iii = G[i](i, i),
                 g_idd = G[i](dim, dim), g_idi = G[i](dim, i);
    const double a = g_idi * g_idi / g_idd - g_iii,
                 b = k_ii - g_idi * k_id / g_idd;
    const double s = (-b - std::sqrt(b * b - 4.0 * a * beta)) / (2.0 * a);
    (*w)(i, i) = s;
    (*w)(i, dim) = (k_id - s * g_idi) / g_idd;
  }
  return FmllrAuxf(beta, K, G, *w) - before;
}

double ComputeFmllrOffset(const MatrixD &K, const std::vector<MatrixD> &G,
                          MatrixD *w) {
  const int32 dim = static_cast<int32>(G.size());
  LK_ASSERT(w->rows() == dim && w->cols() == dim + 1);
  double impr = 0.0;
  for (int32 i = 0; i < dim; ++i) {
    // The row's auxiliary function in b_i alone is quadratic:
    // b_i (K_i,d - sum_j a_ij G_i(j,d)) - 1/2 b_i^2 G_i(d,d) + const.
    const double lin = K(i, dim) - w->row(i).head(dim).dot(
                                       G[i].col(dim).head(dim));
    const double quad = G[i](dim, dim);
    auto f = [&](double bi) { return bi * lin - 0.5 * bi * bi * quad; };
    const double old_b = (*w)(i, dim), new_b = lin / quad;
    impr += f(new_b) - f(old_b);
    (*w)(i, dim) = new_b;
  }
  return impr;
}

bool FmllrDiagGmmAccs::Update(const FmllrOptions &opts, MatrixD *transform,
                              double *objf_impr,
                              std::vector<double> *objf_per_iter) const {
  opts.Validate();
  const int32 dim = Dim();
  if (transform->rows() != dim || transform->cols() != dim + 1)
    LK_ERR << "fMLLR: starting transform is " << transform->rows() << " x "
           << transform->cols() << ", expected " << dim << " x " << dim + 1;
  *objf_impr = 0.0;
  if (objf_per_iter) objf_per_iter->clear();
  if (!(beta_ > opts.min_count)) return false;
  if (opts.update_type == "full")
    *objf_impr = ComputeFmllrFull(beta_, K_, G_, opts.num_iters, transform,
                                  objf_per_iter);
  else if (opts.update_type == "diag")
    *objf_impr = ComputeFmllrDiagonal(beta_, K_, G_, transform);
  else if (opts.update_type == "offset")
    *objf_impr = ComputeFmllrOffset(K_, G_, transform);
  return true;
}

}  // namespace lipkit
