// gmmbin/gmm-acc-stats-ali.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "gmm/am-diag-gmm.h"
#include "hmm/alignment-utils.h"
#include "matrix/table-types.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Accumulate statistics for GMM training from alignments: transition\n"
        "counts and, for each pdf, the Gaussian statistics of its frames.\n"
        "\n"
        "Usage: gmm-acc-stats-ali [options] <model-in> <feature-rspecifier> "
        "<alignments-rspecifier> <stats-out>\n"
        "e.g.: gmm-acc-stats-ali 0.mdl ark:feats.ark ark:ali_equal.ark "
        "/tmp/0.acc\n";
    ParseOptions po(usage);
    bool binary = true;
    float max_fail_frac = 0.0f;
    po.Register("binary", &binary, "Write output in binary mode");
    po.Register("max-fail-frac", &max_fail_frac,
                "Exit with success if at most this fraction of utterances "
                "failed");
    po.Read(argc, argv);
    if (po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    TransitionModel trans_model;
    AmDiagGmm am;
    ReadGmmModel(po.GetArg(1), &trans_model, &am);
    const std::string feats_rspec = po.GetArg(2);
    SequentialBaseFloatMatrixReader feature_reader(feats_rspec);
    RandomAccessInt32VectorReader alignment_reader(po.GetArg(3));
    AccumAmDiagGmm accs;
    accs.Init(am);
    VectorD trans_accs = VectorD::Zero(trans_model.NumTransitionIds() + 1);
    int64 num_done = 0, num_err = 0, frames = 0;
    double tot_like = 0.0;
    for (; !feature_reader.Done(); feature_reader.Next()) {
      const std::string &key = feature_reader.Key();
      const MatrixF &feats = feature_reader.Value();
      if (feats.cols() != am.Dim())
        LK_ERR << "Features for utterance " << key << " in " << feats_rspec
               << " have dimension " << feats.cols() << ", the model expects "
               << am.Dim();
      if (!alignment_reader.HasKey(key)) {
        LK_WARN << "No alignment for utterance " << key;
        ++num_err;
        continue;
      }
      const std::vector<int32> &ali = alignment_reader.Value(key);
      std::string error;
      if (static_cast<Eigen::Index>(ali.size()) != feats.rows()) {
        LK_WARN << "Skipping utterance " << key << ": alignment has "
                << ali.size() << " frames, features " << feats.rows();
        ++num_err;
        continue;
      }
      if (!CheckAlignment(trans_model, ali, &error)) {
        LK_WARN << "Skipping utterance " << key << ": " << error;
        ++num_err;
        continue;
      }
      tot_like += AccumulateFromAlignment(trans_model, am, feats, ali, &accs,
                                          &trans_accs);
      frames += feats.rows();
      ++num_done;
    }
    bool ok = feature_reader.Close();
    LK_LOG << "Done " << num_done << " files, " << num_err << " with errors.";
    LK_LOG << "Overall avg like per frame (Gaussian only) = "
           << (frames ? tot_like / frames : 0.0) << " over " << frames
           << " frames.";
    if (num_done == 0) LK_ERR << "No utterances accumulated";
    WriteKaldiObjectAtomic(po.GetArg(4), binary, [&](std::ostream &os) {
      WriteKaldiVector(os, binary, trans_accs);
      accs.Write(os, binary);
    });
    int64 total = num_done + num_err;
    return (ok && num_err <= max_fail_frac * total) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
