// gmm/init-model.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "gmm/init-model.h"

#include "base/log.h"

namespace lipkit {

void InitAmGmmFromTreeStats(const ContextDependency &tree,
                            const BuildTreeStats &stats, double var_floor,
                            AmDiagGmm *am, VectorD *occs,
                            std::vector<int32> *empty_pdfs) {
  const EventMap *map = tree.ToPdfMap();
  const int32 num_pdfs = tree.NumPdfs();
  if (map == nullptr || num_pdfs <= 0) LK_ERR << "The tree has no pdfs";
  if (stats.empty()) LK_ERR << "No tree statistics";
  std::vector<GaussStats> per_pdf(num_pdfs);
  GaussStats global;
  for (const auto &p : stats) {
    int32 pdf;
    if (!tree.ToPdfMap()->Map(p.first, &pdf) || pdf < 0 || pdf >= num_pdfs)
      LK_ERR << "Tree statistics for event " << EventToString(p.first)
             << " map to no pdf of the tree (were the tree and the "
                "statistics made with the same context width and phones?)";
    per_pdf[pdf].Add(p.second);
    global.Add(p.second);
  }
  if (global.Count() <= 0) LK_ERR << "The tree statistics have no frames";
  const int32 dim = global.Dim();
  auto mean_var = [&](const GaussStats &g, VectorD *mean, VectorD *var) {
    *mean = g.Sum() / g.Count();
    *var = g.SumSq() / g.Count() - mean->cwiseProduct(*mean);
    for (int32 d = 0; d < dim; ++d)
      if ((*var)[d] < var_floor) (*var)[d] = var_floor;
  };
  VectorD gmean, gvar;
  mean_var(global, &gmean, &gvar);
  am->Init(num_pdfs, gmean, gvar);
  *occs = VectorD::Zero(num_pdfs);
  empty_pdfs->clear();
  for (int32 pdf = 0; pdf < num_pdfs; ++pdf) {
    if (per_pdf[pdf].Count() <= 0) {
      empty_pdfs->push_back(pdf);
      continue;
    }
    (*occs)[pdf] = per_pdf[pdf].Count();
    VectorD mean, var;
    mean_var(per_pdf[pdf], &mean, &var);
    am->GetPdf(pdf).SetParams(VectorD::Ones(1), mean.transpose(), var.transpose());
  }
}

}  // namespace lipkit
