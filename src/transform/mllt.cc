// transform/mllt.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "transform/mllt.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "base/log.h"
#include "matrix/kaldi-matrix.h"
#include "transform/transform-common.h"
#include "util/io-funcs.h"

namespace lipkit {

void MlltAccs::Init(int32 dim) {
  beta_ = 0.0;
  G_.assign(dim, MatrixD::Zero(dim, dim));
}

void MlltAccs::SetRandPrune(float rand_prune, uint32 seed) {
  if (!(rand_prune >= 0.0f))
    LK_ERR << "--rand-prune must be >= 0, got " << rand_prune;
  rand_prune_ = rand_prune;
  rng_.seed(seed);
}

double MlltAccs::AccumulateFromGmm(const DiagGmm &gmm, const MatrixF &feats,
                                   const VectorF *weights) {
  VectorF loglikes;
  MatrixF post;
  gmm.ComponentPosteriors(feats, &loglikes, &post);
  double tot = 0.0;
  if (weights != nullptr) {
    LK_ASSERT(weights->size() == feats.rows());
    post = weights->asDiagonal() * post;
    tot = weights->cast<double>().dot(loglikes.cast<double>());
  } else {
    tot = loglikes.cast<double>().sum();
  }
  if (rand_prune_ > 0.0f) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (Eigen::Index t = 0; t < post.rows(); ++t)
      for (Eigen::Index m = 0; m < post.cols(); ++m) {
        float &p = post(t, m);
        if (p < rand_prune_) p = (u(rng_) * rand_prune_ < p) ? rand_prune_ : 0.0f;
      }
  }
  AccumulateFromPosteriors(gmm, feats, post);
  return tot;
}

void MlltAccs::AccumulateFromPosteriors(const DiagGmm &gmm,
                                        const MatrixF &feats,
                                        const MatrixF &posteriors) {
  const int32 dim = Dim(), num_gauss = gmm.NumGauss();
  LK_ASSERT(gmm.Dim() == dim && feats.cols() == dim);
  LK_ASSERT(posteriors.rows() == feats.rows() &&
            posteriors.cols() == num_gauss);
  MatrixD means, vars;
  gmm.GetMeans(&means);
  gmm.GetVars(&vars);
  const MatrixD x = feats.cast<double>();
  // Column m holds vec(S_m), S_m = sum_t gamma_tm (x_t - mu_m)(x_t - mu_m)^T;
  // then every G_i is one column of (S stacked) * inv_vars in a single
  // product instead of Dim rank-one updates per frame and Gaussian.
  // Column-major, so that each column (one vec(S_m), one G_i) is contiguous.
  Eigen::MatrixXd scatter(static_cast<Eigen::Index>(dim) * dim, num_gauss);
  MatrixD inv_vars = vars.cwiseInverse();
  for (int32 m = 0; m < num_gauss; ++m) {
    const VectorD gamma = posteriors.col(m).cast<double>();
    const double occ = gamma.sum();
    beta_ += occ;
    if (occ == 0.0) {
      scatter.col(m).setZero();
      continue;
    }
    MatrixD diff = x.rowwise() - means.row(m);
    MatrixD s = diff.transpose() * gamma.asDiagonal() * diff;
    scatter.col(m) = Eigen::Map<const VectorD>(s.data(), s.size());
  }
  const Eigen::MatrixXd g_all = scatter * inv_vars;  // dim^2 x dim
  for (int32 i = 0; i < dim; ++i)
    G_[i] += Eigen::Map<const MatrixD>(g_all.col(i).data(), dim, dim);
}

void MlltAccs::Add(const MlltAccs &other) {
  if (other.Dim() != Dim())
    LK_ERR << "Cannot add MLLT statistics of dimension " << other.Dim()
           << " to dimension " << Dim();
  beta_ += other.beta_;
  for (int32 i = 0; i < Dim(); ++i) G_[i] += other.G_[i];
}

void MlltAccs::Write(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "<MlltAccs>");
  if (!binary) os << '\n';
  WriteBasicType(os, binary, beta_);
  WriteBasicType(os, binary, Dim());
  WriteToken(os, binary, "<G>");
  if (!binary) os << '\n';
  for (const MatrixD &g : G_) WritePackedSymmetric(os, binary, g);
  WriteToken(os, binary, "</MlltAccs>");
  if (!binary) os << '\n';
}

void MlltAccs::Read(std::istream &is, bool binary, bool add) {
  ExpectToken(is, binary, "<MlltAccs>");
  double beta;
  int32 dim;
  ReadBasicType(is, binary, &beta);
  ReadBasicType(is, binary, &dim);
  if (dim <= 0) LK_ERR << "MLLT statistics with dimension " << dim;
  if (add && !G_.empty()) {
    if (dim != Dim())
      LK_ERR << "MLLT statistics of dimension " << dim
             << " do not match earlier files' dimension " << Dim();
  } else {
    Init(dim);
  }
  ExpectToken(is, binary, "<G>");
  for (int32 i = 0; i < dim; ++i) {
    MatrixD g;
    ReadPackedSymmetric(is, binary, &g);
    if (g.rows() != dim || g.cols() != dim)
      LK_ERR << "MLLT statistics: G_" << i << " is " << g.rows() << " x "
             << g.cols() << ", expected " << dim << " x " << dim;
    G_[i] += g;
  }
  ExpectToken(is, binary, "</MlltAccs>");
  beta_ += beta;
}

double MlltAuxf(double beta, const std::vector<MatrixD> &G, const MatrixD &a) {
  double objf = beta * std::log(std::abs(a.determinant()));
  for (size_t i = 0; i < G.size(); ++i)
    objf -= 0.5 * a.row(i).dot(G[i] * a.row(i).transpose());
  return objf;
}

void MlltUpdate(double beta, const std::vector<MatrixD> &G, int32 num_iters,
                MatrixD *a, double *objf_impr,
                std::vector<double> *objf_per_iter) {
  const int32 dim = static_cast<int32>(G.size());
  if (dim == 0 || a->rows() != dim || a->cols() != dim)
    LK_ERR << "MLLT update: statistics of dimension " << dim
           << ", transform " << a->rows() << " x " << a->cols();
  if (!(beta > 0.0)) LK_ERR << "MLLT update: no frames in the statistics";
  if (beta < 10.0 * dim)
    LK_WARN << "MLLT update: very small count " << beta << " for dimension "
            << dim;
  std::vector<Eigen::LLT<MatrixD>> g_chol(dim);
  for (int32 i = 0; i < dim; ++i) {
    g_chol[i].compute(G[i]);
    if (g_chol[i].info() != Eigen::Success || !(g_chol[i].rcond() > 1.0e-12))
      LK_ERR << "MLLT update: G_" << i
             << " is singular or not positive definite (too little data, or "
                "a constant feature dimension?)";
  }
  const double start = MlltAuxf(beta, G, *a);
  if (objf_per_iter) objf_per_iter->assign(1, start);
  double prev = start;
  for (int32 p = 0; p < num_iters; ++p) {
    for (int32 i = 0; i < dim; ++i) {
      // Row i of A^{-T} is the cofactor row up to det(A), a scale that the
      // sqrt(beta / ...) normalisation below cancels.
      const MatrixD inv_t = a->partialPivLu().inverse().transpose();
      const VectorD c = inv_t.row(i).transpose();
      const VectorD ginv_c = g_chol[i].solve(c);
      const double before = beta * std::log(std::abs(a->row(i).dot(c))) -
                            0.5 * a->row(i).dot(G[i] * a->row(i).transpose());
      a->row(i) = (std::sqrt(beta / c.dot(ginv_c)) * ginv_c).transpose();
      const double after = beta * std::log(std::abs(a->row(i).dot(c))) -
                           0.5 * a->row(i).dot(G[i] * a->row(i).transpose());
      if (after < before - std::abs(before) * 1.0e-05)
        LK_ERR << "MLLT update: objective decreased in row " << i << " ("
               << before << " -> " << after << ")";
    }
    const double objf = MlltAuxf(beta, G, *a);
    if (objf_per_iter) objf_per_iter->push_back(objf);
    if (p < 10 || p % 10 == 0 || p == num_iters - 1)
      LK_LOG << "MLLT objective improvement per frame by iteration " << p
             << " is " << (objf - start) / beta << " (this iteration "
             << (objf - prev) / beta << ")";
    prev = objf;
  }
  if (objf_impr) *objf_impr = prev - start;
  LK_LOG << "MLLT objective improvement " << (prev - start) / beta
         << " per frame over " << beta << " frames (" << num_iters
         << " iterations)";
}

}  // namespace lipkit
