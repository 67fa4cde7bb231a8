// gmmbin/gmm-init-model.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "gmm/init-model.h"
#include "matrix/kaldi-matrix.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Initialize a GMM-HMM from a decision tree and the tree statistics:\n"
        "the transition model of the tree and topology, and one Gaussian per\n"
        "pdf from the statistics of the events that map to it.\n"
        "\n"
        "Usage: gmm-init-model [options] <tree-in> <tree-stats-in> "
        "<topo-file> <model-out>\n"
        "e.g.: gmm-init-model --write-occs=/tmp/1.occs tree treeacc topo "
        "/tmp/1.mdl\n";
    ParseOptions po(usage);
    bool binary = true;
    double var_floor = 0.01;
    std::string occs_wx;
    po.Register("binary", &binary, "Write output in binary mode");
    po.Register("var-floor", &var_floor,
                "Variance floor of the initial Gaussians (absolute)");
    po.Register("write-occs", &occs_wx,
                "File to write the occupancy of each pdf to (a Kaldi vector)");
    po.Read(argc, argv);
    if (po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    if (!(var_floor > 0.0)) LK_ERR << "--var-floor must be > 0, got " << var_floor;
    ContextDependency tree;
    ReadContextDependency(po.GetArg(1), &tree);
    BuildTreeStats stats;
    ReadTreeStatsFile(po.GetArg(2), &stats);
    HmmTopology topo;
    {
      bool b;
      Input in(po.GetArg(3), &b);
      topo.Read(in.Stream(), b);
    }
    TransitionModel trans_model(tree, topo);
    AmDiagGmm am;
    VectorD occs;
    std::vector<int32> empty;
    InitAmGmmFromTreeStats(tree, stats, var_floor, &am, &occs, &empty);
    for (int32 pdf : empty)
      LK_WARN << "Pdf " << pdf << " of the tree has no statistics: it gets "
              << "the global mean and variance";
    WriteGmmModel(po.GetArg(4), binary, trans_model, am);
    if (!occs_wx.empty()) {
      VectorF occs_f = occs.cast<float>();
      WriteKaldiObjectAtomic(occs_wx, binary, [&](std::ostream &os) {
        WriteKaldiVector(os, binary, occs_f);
      });
    }
    LK_LOG << "Wrote a model with " << am.NumPdfs() << " pdfs ("
           << empty.size() << " without statistics), "
           << trans_model.NumTransitionIds() << " transition-ids, from "
           << occs.sum() << " frames.";
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
