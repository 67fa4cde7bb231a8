// gmmbin/gmm-init-mono.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "gmm/gmm-train.h"
#include "matrix/table-types.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"
#include "util/text-utils.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Initialize a monophone GMM-HMM from a flat start: every pdf gets one\n"
        "Gaussian with the global mean and variance of --train-feats (mean 0,\n"
        "variance 1 without it).  Writes the model and the monophone tree.\n"
        "\n"
        "Usage: gmm-init-mono [options] <topology-in> <dim> <model-out> "
        "<tree-out>\n"
        "e.g.: gmm-init-mono --train-feats=ark:feats.ark lang/topo 13 "
        "/tmp/0.mdl /tmp/tree\n";
    ParseOptions po(usage);
    bool binary = true;
    std::string train_feats, shared_phones;
    po.Register("binary", &binary, "Write output in binary mode");
    po.Register("train-feats", &train_feats,
                "rspecifier of features for the global mean and variance");
    po.Register("shared-phones", &shared_phones,
                "rxfilename of phone sets (one per line) that share pdfs, "
                "e.g. lang/phones/sets.int");
    po.Read(argc, argv);
    if (po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    std::string topo_rx = po.GetArg(1), dim_str = po.GetArg(2),
                model_wx = po.GetArg(3), tree_wx = po.GetArg(4);
    int32 dim;
    if (!ConvertStringToInteger(dim_str, &dim) || dim <= 0)
      LK_ERR << "Bad feature dimension '" << dim_str << "'";
    HmmTopology topo;
    {
      bool b;
      Input in(topo_rx, &b);
      topo.Read(in.Stream(), b);
    }
    VectorD mean = VectorD::Zero(dim), var = VectorD::Ones(dim);
    if (!train_feats.empty()) {
      FeatureMoments moments;
      int64 num_utts = 0;
      SequentialBaseFloatMatrixReader reader(train_feats);
      for (; !reader.Done(); reader.Next(), ++num_utts) {
        const MatrixF &feats = reader.Value();
        if (feats.cols() != dim)
          LK_ERR << "Features for utterance " << reader.Key() << " in "
                 << train_feats << " have dimension " << feats.cols()
                 << ", expected " << dim;
        moments.Accumulate(feats);
      }
      if (!reader.Close()) LK_ERR << "Error reading " << train_feats;
      if (moments.Count() == 0)
        LK_ERR << "No frames in --train-feats=" << train_feats;
      moments.Get(&mean, &var);
      LK_LOG << "Global mean and variance from " << moments.Count()
             << " frames of " << num_utts << " utterances.";
    }
    std::vector<std::vector<int32>> sets;
    if (!shared_phones.empty()) ReadPhoneSets(shared_phones, &sets);
    ContextDependency tree;
    TransitionModel trans_model;
    AmDiagGmm am;
    InitMonophoneModel(topo, sets, mean, var, &tree, &trans_model, &am);
    WriteGmmModel(model_wx, binary, trans_model, am);
    WriteKaldiObjectAtomic(tree_wx, binary,
                           [&](std::ostream &os) { tree.Write(os, binary); });
    LK_LOG << "Wrote a monophone model with " << trans_model.GetPhones().size()
           << " phones, " << am.NumPdfs() << " pdfs and "
           << trans_model.NumTransitionIds() << " transition-ids.";
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
