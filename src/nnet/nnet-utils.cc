// nnet/nnet-utils.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nnet/nnet-utils.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "base/log.h"
#include "util/text-utils.h"

namespace lipkit {

void ParseIndexList(const std::string &spec, int32 num,
                    std::vector<int32> *indices) {
  *indices = ParseIndexList(spec, "component list");
  if (indices->empty()) LK_ERR << "Empty component list '" << spec << "'";
  const int32 top = *std::max_element(indices->begin(), indices->end());
  if (top >= num)
    LK_ERR << "Component " << top << " in '" << spec
           << "' does not exist; the network has " << num << " components";
}

void AverageNnets(const std::vector<const Nnet<BaseFloat> *> &models,
                  const std::vector<double> &weights, Nnet<BaseFloat> *out) {
  if (models.empty()) LK_ERR << "No models to average";
  if (!weights.empty() && weights.size() != models.size())
    LK_ERR << "Got " << weights.size() << " weights for " << models.size()
           << " models";
  const Nnet<BaseFloat> &first = *models[0];
  double wsum = 0;
  for (size_t m = 0; m < models.size(); m++) {
    const Nnet<BaseFloat> &n = *models[m];
    if (n.NumComponents() != first.NumComponents())
      LK_ERR << "Model " << m << " has " << n.NumComponents()
             << " components, model 0 has " << first.NumComponents();
    for (int32 c = 0; c < n.NumComponents(); c++) {
      const auto &a = first.GetComponent(c), &b = n.GetComponent(c);
      if (std::string(a.Type()) != b.Type() || a.InputDim() != b.InputDim() ||
          a.OutputDim() != b.OutputDim())
        LK_ERR << "Model " << m << " component " << c << " is " << b.Type()
               << " " << b.InputDim() << " -> " << b.OutputDim()
               << ", model 0 has " << a.Type() << " " << a.InputDim()
               << " -> " << a.OutputDim();
    }
    double w = weights.empty() ? 1.0 : weights[m];
    if (!(w >= 0)) LK_ERR << "Averaging weights must be >= 0";
    wsum += w;
  }
  if (!(wsum > 0)) LK_ERR << "Averaging weights sum to zero";
  VectorD acc = VectorD::Zero(first.NumParams());
  VectorF p;
  for (size_t m = 0; m < models.size(); m++) {
    models[m]->GetParams(&p);
    acc += ((weights.empty() ? 1.0 : weights[m]) / wsum) * p.cast<double>();
  }
  *out = first;
  out->SetParams(acc.cast<BaseFloat>());
}

PdfPrior::PdfPrior(const VectorD &counts, double scale, double floor) {
  if (counts.size() == 0) LK_ERR << "Empty prior vector";
  if ((counts.array() < 0).any() || !counts.allFinite())
    LK_ERR << "Prior counts must be finite and >= 0";
  double total = counts.sum();
  if (!(total > 0)) LK_ERR << "Prior counts sum to zero";
  log_prior_.resize(counts.size());
  for (int32 i = 0; i < counts.size(); i++) {
    double p = counts(i) / total;
    log_prior_(i) = p < floor ? 1e10f : static_cast<float>(scale * std::log(p));
  }
}

void PdfPrior::SubtractOnLogPost(MatrixF *log_post) const {
  if (log_post->cols() != Dim())
    LK_ERR << "Prior has dim " << Dim() << " but the network outputs "
           << log_post->cols();
  log_post->rowwise() -= log_prior_.transpose();
}

void AccumulateFeatureStats(const MatrixF &feats, VectorD *sum,
                            VectorD *sum_sq, double *count) {
  if (sum->size() == 0) {
    sum->setZero(feats.cols());
    sum_sq->setZero(feats.cols());
  }
  LK_ASSERT(sum->size() == feats.cols());
  MatrixD f = feats.cast<double>();
  *sum += f.colwise().sum().transpose();
  *sum_sq += f.array().square().matrix().colwise().sum().transpose();
  *count += feats.rows();
}

}  // namespace lipkit
