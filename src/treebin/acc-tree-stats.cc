// treebin/acc-tree-stats.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "gmm/am-diag-gmm.h"
#include "hmm/tree-accu.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Accumulate statistics for decision-tree building: for each frame of\n"
        "the alignments, the event (phones of the context window, pdf class)\n"
        "and the Gaussian statistics of the frames of each event.\n"
        "\n"
        "Usage: acc-tree-stats [options] <model-in> <features-rspecifier> "
        "<alignments-rspecifier> <tree-accs-out>\n"
        "e.g.: acc-tree-stats --ci-phones=1 1.mdl ark:feats.ark ark:ali_1.ark "
        "/tmp/treeacc\n";
    ParseOptions po(usage);
    bool binary = true;
    float max_fail_frac = 0.0f;
    AccumulateTreeStatsOptions opts;
    po.Register("binary", &binary, "Write output in binary mode");
    po.Register("max-fail-frac", &max_fail_frac,
                "Exit with success if at most this fraction of utterances "
                "failed");
    opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    const std::vector<int32> ci_phones = opts.CiPhones();
    TransitionModel trans_model;
    AmDiagGmm am;
    ReadGmmModel(po.GetArg(1), &trans_model, &am);
    for (int32 p : ci_phones)
      if (!trans_model.GetTopo().IsPhone(p))
        LK_ERR << "--ci-phones names phone " << p
               << ", which is not in the model's topology";
    const std::string feats_rspec = po.GetArg(2);
    SequentialBaseFloatMatrixReader feature_reader(feats_rspec);
    RandomAccessInt32VectorReader alignment_reader(po.GetArg(3));
    TreeStatsAccumulator acc;
    int64 num_done = 0, num_err = 0, frames = 0;
    Eigen::Index dim = -1;
    for (; !feature_reader.Done(); feature_reader.Next()) {
      const std::string &key = feature_reader.Key();
      const MatrixF &feats = feature_reader.Value();
      // Only the model's transition model is used: the features may be
      // new ones (LDA, fMLLR) of another dimension than the model's, as
      // in the LDA+MLLT and SAT steps; they must agree among themselves.
      if (dim < 0) dim = feats.cols();
      if (feats.cols() != dim)
        LK_ERR << "Features for utterance " << key << " in " << feats_rspec
               << " have dimension " << feats.cols() << ", earlier ones "
               << dim;
      if (!alignment_reader.HasKey(key)) {
        LK_WARN << "No alignment for utterance " << key;
        ++num_err;
        continue;
      }
      const std::vector<int32> &ali = alignment_reader.Value(key);
      if (static_cast<Eigen::Index>(ali.size()) != feats.rows()) {
        LK_WARN << "Skipping utterance " << key << ": alignment has "
                << ali.size() << " frames, features " << feats.rows();
        ++num_err;
        continue;
      }
      std::string error;
      if (!AccumulateTreeStats(trans_model, opts, ci_phones, ali, feats, &acc,
                               &error)) {
        LK_WARN << "Skipping utterance " << key << ": " << error;
        ++num_err;
        continue;
      }
      frames += feats.rows();
      ++num_done;
    }
    bool ok = feature_reader.Close();
    LK_LOG << "Accumulated tree statistics for " << num_done
           << " utterances (" << frames << " frames, " << acc.NumEvents()
           << " events); " << num_err << " had errors.";
    if (num_done == 0) LK_ERR << "No utterances accumulated";
    BuildTreeStats stats;
    acc.Get(&stats);
    WriteTreeStatsFile(po.GetArg(4), binary, stats);
    int64 total = num_done + num_err;
    return (ok && num_err <= max_fail_frac * total) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
