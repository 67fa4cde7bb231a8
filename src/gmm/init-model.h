// gmm/init-model.h -- Kaldi's gmm-init-model: one diagonal Gaussian per
// leaf of a decision tree from the pooled tree statistics.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_GMM_INIT_MODEL_H_
#define LIPKIT_GMM_INIT_MODEL_H_

#include <vector>

#include "gmm/am-diag-gmm.h"
#include "tree/context-dep.h"
#include "tree/tree-stats.h"

namespace lipkit {

/// For each pdf of `tree`, the Gaussian (mean, variance floored at
/// `var_floor`) of the statistics of the events that map to it; pdfs that
/// no event reaches get the global Gaussian of all statistics and are listed
/// in *empty_pdfs.  *occs gets the count per pdf.  Throws naming the event
/// if an event maps to no pdf.
void InitAmGmmFromTreeStats(const ContextDependency &tree,
                            const BuildTreeStats &stats, double var_floor,
                            AmDiagGmm *am, VectorD *occs,
                            std::vector<int32> *empty_pdfs);

}  // namespace lipkit

#endif  // LIPKIT_GMM_INIT_MODEL_H_
