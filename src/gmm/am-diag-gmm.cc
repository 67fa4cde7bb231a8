// gmm/am-diag-gmm.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).

// GCC 12 with AVX-512 reports false -Wmaybe-uninitialized inside Eigen's
// vectorised reductions (sum, maxCoeff) of float data.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include "gmm/am-diag-gmm.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <queue>
#include <sstream>

#include "base/log.h"
#include "util/io-funcs.h"
#include "util/kaldi-io.h"

namespace lipkit {

void AmDiagGmm::Init(int32 num_pdfs, const VectorD &mean, const VectorD &var) {
  LK_ASSERT(num_pdfs > 0 && mean.size() == var.size() && mean.size() > 0);
  DiagGmm gmm(1, static_cast<int32>(mean.size()));
  gmm.SetParams(VectorD::Ones(1), mean.transpose(), var.transpose());
  gmms_.assign(num_pdfs, gmm);
}

int32 AmDiagGmm::NumGauss() const {
  int32 n = 0;
  for (const DiagGmm &g : gmms_) n += g.NumGauss();
  return n;
}

void AmDiagGmm::LogLikelihoods(const MatrixF &feats,
                               const std::vector<int32> &pdfs,
                               MatrixF *loglikes) const {
  if (feats.cols() != Dim())
    LK_ERR << "AmDiagGmm: features have dimension " << feats.cols()
           << ", the model " << Dim();
  int32 total = 0;
  for (int32 p : pdfs) {
    LK_ASSERT(p >= 0 && p < NumPdfs());
    total += gmms_[p].NumGauss();
  }
  // Stack [means_invvars | -0.5 inv_vars] of every Gaussian so that all
  // component log-likelihoods come from one product with [x | x^2].
  const int32 d = Dim();
  MatrixF params(total, 2 * d);
  VectorF gconsts(total);
  int32 row = 0;
  for (int32 p : pdfs) {
    const DiagGmm &g = gmms_[p];
    MatrixD means, vars;
    g.GetMeans(&means);
    g.GetVars(&vars);
    MatrixD inv = vars.cwiseInverse();
    params.block(row, 0, g.NumGauss(), d) = means.cwiseProduct(inv).cast<float>();
    params.block(row, d, g.NumGauss(), d) = (-0.5 * inv).cast<float>();
    gconsts.segment(row, g.NumGauss()) = g.gconsts();
    row += g.NumGauss();
  }
  MatrixF x(feats.rows(), 2 * d);
  x.leftCols(d) = feats;
  x.rightCols(d) = feats.array().square().matrix();
  MatrixF comp = x * params.transpose();
  comp.rowwise() += gconsts.transpose();
  loglikes->resize(feats.rows(), pdfs.size());
  row = 0;
  for (size_t j = 0; j < pdfs.size(); ++j) {
    int32 n = gmms_[pdfs[j]].NumGauss();
    for (Eigen::Index t = 0; t < feats.rows(); ++t) {
      auto seg = comp.row(t).segment(row, n);
      float mx = seg.maxCoeff();
      (*loglikes)(t, j) = std::isfinite(mx)
                              ? mx + std::log((seg.array() - mx).exp().sum())
                              : mx;
    }
    row += n;
  }
}

void AmDiagGmm::SplitByCount(const VectorD &state_occs, int32 target_components,
                             float perturb_factor, float power, float min_count,
                             std::mt19937 *rng) {
  if (state_occs.size() != NumPdfs())
    LK_ERR << "SplitByCount: " << state_occs.size() << " occupancies for "
           << NumPdfs() << " pdfs";
  std::vector<int32> targets(NumPdfs());
  int32 cur_total = 0;
  for (int32 p = 0; p < NumPdfs(); ++p) {
    targets[p] = gmms_[p].NumGauss();
    cur_total += targets[p];
  }
  // Greedy allocation: the next Gaussian goes to the pdf with the largest
  // occ^power per Gaussian, as long as each Gaussian keeps min_count frames.
  typedef std::pair<double, int32> Item;
  std::priority_queue<Item> queue;
  auto key = [&](int32 p) {
    return std::pow(std::max(state_occs[p], 0.0), power) / targets[p];
  };
  for (int32 p = 0; p < NumPdfs(); ++p) queue.push({key(p), p});
  while (cur_total < target_components && !queue.empty()) {
    int32 p = queue.top().second;
    queue.pop();
    if (state_occs[p] / (targets[p] + 1) < min_count) continue;
    ++targets[p];
    ++cur_total;
    queue.push({key(p), p});
  }
  for (int32 p = 0; p < NumPdfs(); ++p)
    gmms_[p].Split(targets[p], perturb_factor, rng);
}

void AmDiagGmm::MergeByCount(const VectorD &state_occs,
                             int32 target_components, float power,
                             float min_count) {
  if (state_occs.size() != NumPdfs())
    LK_ERR << "MergeByCount: " << state_occs.size() << " occupancies for "
           << NumPdfs() << " pdfs";
  // Targets allocated from one Gaussian per pdf, as Kaldi's
  // GetSplitTargets does, so that the total is the requested one.
  std::vector<int32> targets(NumPdfs(), 1);
  int32 total = NumPdfs();
  typedef std::pair<double, int32> Item;
  std::priority_queue<Item> queue;
  auto key = [&](int32 p) {
    return std::pow(std::max(state_occs[p], 0.0), power) / targets[p];
  };
  for (int32 p = 0; p < NumPdfs(); ++p) queue.push({key(p), p});
  while (total < target_components && !queue.empty()) {
    int32 p = queue.top().second;
    queue.pop();
    if (state_occs[p] / (targets[p] + 1) < min_count) continue;
    ++targets[p];
    ++total;
    queue.push({key(p), p});
  }
  for (int32 p = 0; p < NumPdfs(); ++p)
    if (gmms_[p].NumGauss() > targets[p]) gmms_[p].Merge(targets[p]);
}

void AmDiagGmm::Write(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "<DIMENSION>");
  WriteBasicType(os, binary, Dim());
  WriteToken(os, binary, "<NUMPDFS>");
  WriteBasicType(os, binary, NumPdfs());
  if (!binary) os << "\n";
  for (const DiagGmm &g : gmms_) g.Write(os, binary);
}

void AmDiagGmm::Read(std::istream &is, bool binary) {
  int32 dim, num_pdfs;
  ExpectToken(is, binary, "<DIMENSION>");
  ReadBasicType(is, binary, &dim);
  ExpectToken(is, binary, "<NUMPDFS>");
  ReadBasicType(is, binary, &num_pdfs);
  if (dim <= 0 || num_pdfs <= 0 || num_pdfs > (1 << 24))
    LK_ERR << "AmDiagGmm: bad dimension " << dim << " or number of pdfs "
           << num_pdfs;
  gmms_.resize(num_pdfs);
  for (int32 p = 0; p < num_pdfs; ++p) {
    gmms_[p].Read(is, binary);
    if (gmms_[p].Dim() != dim)
      LK_ERR << "AmDiagGmm: pdf " << p << " has dimension " << gmms_[p].Dim()
             << ", expected " << dim;
  }
}

void AccumAmDiagGmm::Init(const AmDiagGmm &am) {
  accs_.resize(am.NumPdfs());
  for (int32 p = 0; p < am.NumPdfs(); ++p)
    accs_[p].Resize(am.GetPdf(p).NumGauss(), am.Dim());
}

double AccumAmDiagGmm::TotalOccupancy() const {
  double t = 0.0;
  for (const AccumDiagGmm &a : accs_) t += a.TotalOccupancy();
  return t;
}

void AccumAmDiagGmm::Write(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "<NUMPDFS>");
  WriteBasicType(os, binary, NumAccs());
  if (!binary) os << "\n";
  for (const AccumDiagGmm &a : accs_) a.Write(os, binary);
}

void AccumAmDiagGmm::Read(std::istream &is, bool binary, bool add) {
  ExpectToken(is, binary, "<NUMPDFS>");
  int32 n;
  ReadBasicType(is, binary, &n);
  if (n <= 0 || n > (1 << 24)) LK_ERR << "AccumAmDiagGmm: bad number of pdfs " << n;
  if (add && !accs_.empty()) {
    if (n != NumAccs())
      LK_ERR << "AccumAmDiagGmm: cannot add statistics of " << n
             << " pdfs to statistics of " << NumAccs();
  } else {
    accs_.clear();
    accs_.resize(n);
  }
  for (AccumDiagGmm &a : accs_) a.Read(is, binary, add);
}

void MleAmDiagGmmUpdate(const MleDiagGmmOptions &opts,
                        const AccumAmDiagGmm &accs, AmDiagGmm *am,
                        double *objf_change, double *count) {
  if (accs.NumAccs() != am->NumPdfs())
    LK_ERR << "Statistics have " << accs.NumAccs() << " pdfs, the model "
           << am->NumPdfs();
  *objf_change = 0.0;
  *count = 0.0;
  int32 floored = 0, removed = 0;
  for (int32 p = 0; p < am->NumPdfs(); ++p) {
    double o, c;
    int32 f, r;
    MleDiagGmmUpdate(opts, accs.GetAcc(p), &am->GetPdf(p), &o, &c, &f, &r);
    *objf_change += o;
    *count += c;
    floored += f;
    removed += r;
  }
  LK_LOG << "GMM update: objf change per frame " << *objf_change / std::max(*count, 1.0)
         << " over " << *count << " frames; " << floored
         << " variance elements floored, " << removed << " Gaussians removed.";
}

double AccumulateFromAlignment(const TransitionModel &trans_model,
                               const AmDiagGmm &am, const MatrixF &feats,
                               const std::vector<int32> &alignment,
                               AccumAmDiagGmm *accs, VectorD *trans_accs) {
  LK_ASSERT(static_cast<Eigen::Index>(alignment.size()) == feats.rows());
  // Group frames by pdf so that each GMM sees its frames as one matrix.
  std::vector<std::vector<int32>> frames(am.NumPdfs());
  for (size_t t = 0; t < alignment.size(); ++t) {
    int32 tid = alignment[t];
    (*trans_accs)[tid] += 1.0;
    frames[trans_model.TransitionIdToPdf(tid)].push_back(static_cast<int32>(t));
  }
  double tot = 0.0;
  for (int32 p = 0; p < am.NumPdfs(); ++p) {
    if (frames[p].empty()) continue;
    MatrixF x(frames[p].size(), feats.cols());
    for (size_t i = 0; i < frames[p].size(); ++i) x.row(i) = feats.row(frames[p][i]);
    tot += accs->GetAcc(p).AccumulateFromGmm(am.GetPdf(p), x, nullptr);
  }
  return tot;
}

void ReadGmmModel(const std::string &rxfilename, TransitionModel *trans_model,
                  AmDiagGmm *am) {
  bool binary;
  Input in(rxfilename, &binary);
  try {
    trans_model->Read(in.Stream(), binary);
    am->Read(in.Stream(), binary);
  } catch (const Error &e) {
    LK_ERR << "Reading model " << PrintableRxfilename(rxfilename) << ": "
           << e.message();
  }
  if (am->NumPdfs() != trans_model->NumPdfs())
    LK_ERR << "Model " << PrintableRxfilename(rxfilename) << ": the transition "
           << "model has " << trans_model->NumPdfs() << " pdfs, the acoustic "
           << "model " << am->NumPdfs();
}

void WriteGmmModel(const std::string &wxfilename, bool binary,
                   const TransitionModel &trans_model, const AmDiagGmm &am) {
  WriteKaldiObjectAtomic(wxfilename, binary, [&](std::ostream &os) {
    trans_model.Write(os, binary);
    am.Write(os, binary);
  });
}

}  // namespace lipkit
