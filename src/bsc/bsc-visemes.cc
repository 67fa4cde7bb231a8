// bsc/bsc-visemes.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-visemes.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <map>
#include <set>
#include <utility>

#include "base/log.h"
#include "bsc/bsc-formats.h"
#include "bsc/bsc-weight-table.h"
#include "bsc/nnls.h"
#include "util/kaldi-io.h"

namespace lipkit {

namespace {

// ARKit's names from the Live Link Face columns ("JawOpen" -> "jawOpen"),
// keyed by their lower-case form.
const std::map<std::string, std::string> &ArkitNamesByLower() {
  static const std::map<std::string, std::string> kNames = [] {
    std::map<std::string, std::string> m;
    for (int32 k = 0; k < kLiveLinkNumBlendshapes; ++k) {
      std::string n = LiveLinkFaceColumns()[k];
      n[0] = static_cast<char>(n[0] - 'A' + 'a');
      m[AsciiLower(n)] = n;
    }
    return m;
  }();
  return kNames;
}

}  // namespace

bool IsArkitShapeName(const std::string &name) {
  auto it = ArkitNamesByLower().find(AsciiLower(name));
  return it != ArkitNamesByLower().end() && it->second == name;
}

VisemeTable VisemeTable::Read(const std::string &rxfilename) {
  return Parse(ReadWholeFile(rxfilename), PrintableRxfilename(rxfilename));
}

VisemeTable VisemeTable::Parse(const std::string &text,
                               const std::string &source) {
  WeightTable t = WeightTable::Parse(text, source, "viseme", "shape");
  VisemeTable table;
  table.source_ = source;
  std::vector<std::string> names;
  for (const WeightTableEntry &e : t.entries) names.push_back(e.name);
  ArkitPosesOfTable(t, "viseme", &table.shapes_, &table.poses_);
  table.names_ = BscNames(names, source);
  return table;
}

void ArkitPosesOfTable(const WeightTable &t, const std::string &entry_what,
                       std::vector<std::string> *shapes, MatrixD *poses) {
  shapes->clear();
  std::map<std::string, int32> shape_index;
  for (const WeightTableEntry &e : t.entries) {
    for (const auto &term : e.terms) {
      if (!IsArkitShapeName(term.first)) {
        auto it = ArkitNamesByLower().find(AsciiLower(term.first));
        std::string hint = it != ArkitNamesByLower().end()
                               ? " (did you mean '" + it->second + "'?)"
                               : "";
        LK_ERR << t.Where(e) << ": " << entry_what << " '" << e.name
               << "': unknown ARKit blendshape '" << term.first << "'" << hint;
      }
      if (!(term.second >= 0.0 && term.second <= 1.0))
        LK_ERR << t.Where(e) << ": " << entry_what << " '" << e.name
               << "': weight of '" << term.first << "' must be in [0, 1], got "
               << term.second;
      if (!shape_index.count(term.first)) {
        shape_index[term.first] = static_cast<int32>(shapes->size());
        shapes->push_back(term.first);
      }
    }
  }
  poses->setZero(static_cast<Eigen::Index>(shapes->size()),
                 static_cast<Eigen::Index>(t.entries.size()));
  for (size_t v = 0; v < t.entries.size(); ++v)
    for (const auto &term : t.entries[v].terms)
      (*poses)(shape_index[term.first], static_cast<Eigen::Index>(v)) =
          term.second;
}

std::vector<std::string> VisemeTable::MixedVisemes(
    std::vector<std::string> *mixes) const {
  std::vector<std::string> out;
  if (mixes) mixes->clear();
  const Eigen::Index S = poses_.rows(), V = poses_.cols();
  if (V < 2) return out;
  const double kSumWeight = 1e4;
  for (Eigen::Index v = 0; v < V; ++v) {
    const double norm = poses_.col(v).norm();
    if (norm == 0) continue;  // a neutral pose is no one's mix
    MatrixD a(S + 1, V - 1);
    std::vector<Eigen::Index> others;
    for (Eigen::Index u = 0; u < V; ++u) {
      if (u == v) continue;
      a.col(others.size()).head(S) = poses_.col(u);
      a(S, others.size()) = kSumWeight;
      others.push_back(u);
    }
    VectorD b(S + 1), x;
    b.head(S) = poses_.col(v);
    b(S) = kSumWeight;
    Nnls(a, b, &x);
    double sum = x.sum();
    if (!(sum > 0)) continue;
    x /= sum;
    VectorD fit = VectorD::Zero(S);
    for (size_t k = 0; k < others.size(); ++k) fit += x(k) * poses_.col(others[k]);
    if ((fit - poses_.col(v)).norm() > 1e-6) continue;
    out.push_back(names_.Name(v));
    if (mixes) {
      std::ostringstream os;
      os << names_.Name(v) << " =";
      std::vector<size_t> order;
      for (size_t k = 0; k < others.size(); ++k)
        if (x(k) >= 1e-4) order.push_back(k);
      std::stable_sort(order.begin(), order.end(),
                       [&x](size_t a, size_t b) { return x(a) > x(b); });
      for (size_t i = 0; i < order.size(); ++i)
        os << (i == 0 ? " " : " + ") << std::setprecision(2) << x(order[i])
           << " " << names_.Name(others[order[i]]);
      mixes->push_back(os.str());
    }
  }
  return out;
}

void VisemeSolverOptions::Register(OptionsItf *opts) {
  opts->Register("sum-weight", &sum_weight,
                 "Weight of the row that makes the viseme weights sum to 1 "
                 "(the method of weighting: the larger, the closer the sum "
                 "is to 1 before the final normalisation)");
  opts->Register("ridge", &ridge,
                 "Ridge penalty on the weights (0: plain NNLS; > 0 shares "
                 "the weight of visemes whose poses are alike)");
}

void VisemeSolverOptions::Validate() const {
  if (!(sum_weight >= 1.0 && sum_weight <= 1e6))
    LK_ERR << "--sum-weight must be in [1, 1e6], got " << sum_weight;
  if (!(ridge >= 0.0 && ridge <= 1e3))
    LK_ERR << "--ridge must be in [0, 1000], got " << ridge;
}

VisemeSolver::VisemeSolver(const VisemeTable &table, const BscNames &input,
                           const VisemeSolverOptions &opts)
    : input_dim_(input.Dim()), poses_(table.Poses()),
      sum_weight_(opts.sum_weight), input_names_(input.Names()) {
  opts.Validate();
  const int32 S = static_cast<int32>(table.Shapes().size());
  const int32 V = table.NumVisemes();
  ShapeColumns m = MatchShapeColumns(table.Shapes(), input);
  column_ = std::move(m.column);
  missing_ = std::move(m.missing);
  ignored_ = std::move(m.ignored);
  num_used_ = m.num_used;
  const int32 R = opts.ridge > 0 ? V : 0;
  system_.setZero(S + R + 1, V);
  system_.topRows(S) = poses_;
  if (R > 0)
    system_.middleRows(S, R) =
        std::sqrt(opts.ridge) * MatrixD::Identity(V, V);
  system_.row(S + R).setConstant(sum_weight_);
}

double VisemeSolver::SolveFrame(const float *frame, VectorD *weights) const {
  const Eigen::Index S = poses_.rows();
  VectorD b = VectorD::Zero(system_.rows());
  for (Eigen::Index k = 0; k < S; ++k)
    if (column_[k] >= 0) b(k) = frame[column_[k]];
  b(system_.rows() - 1) = sum_weight_;
  NnlsResult r = Nnls(system_, b, weights);
  if (!r.converged)
    LK_ERR << "NNLS did not converge in " << r.iterations << " steps";
  double sum = weights->sum();
  if (!(sum > 0)) LK_ERR << "viseme weights sum to " << sum;
  *weights /= sum;
  return (poses_ * (*weights) - b.head(S)).norm();
}

void VisemeSolver::Solve(const MatrixF &bsc, MatrixF *visemes,
                         double *sum_sq_residual) const {
  if (bsc.cols() != input_dim_)
    LK_ERR << bsc.cols() << " columns, but the names have " << input_dim_;
  for (Eigen::Index t = 0; t < bsc.rows(); ++t)
    for (Eigen::Index c = 0; c < bsc.cols(); ++c)
      if (!std::isfinite(bsc(t, c)))
        LK_ERR << "non-finite value " << bsc(t, c) << " at frame " << t
               << ", column " << c << " (" << input_names_[c] << ")";
  visemes->resize(bsc.rows(), NumVisemes());
  VectorD w;
  for (Eigen::Index t = 0; t < bsc.rows(); ++t) {
    double res = 0;
    try {
      res = SolveFrame(bsc.row(t).data(), &w);
    } catch (const Error &e) {
      LK_ERR << "frame " << t << ": " << e.message();
    }
    if (sum_sq_residual) *sum_sq_residual += res * res;
    visemes->row(t) = w.transpose().cast<float>();
  }
}

}  // namespace lipkit
