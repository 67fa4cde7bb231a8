// transformbin/gmm-acc-mllt.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "gmm/am-diag-gmm.h"
#include "matrix/table-types.h"
#include "transform/mllt.h"
#include "transform/transform-common.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Accumulate MLLT (semi-tied covariance) statistics from alignments:\n"
        "per feature dimension i, G_i = sum gamma / var_i (x - mu)(x - mu)^T\n"
        "with the Gaussian posteriors within each frame's pdf.\n"
        "\n"
        "Usage: gmm-acc-mllt [options] <model-in> <features-rspecifier> "
        "<alignments-rspecifier> <mllt-accs-out>\n"
        "e.g.: gmm-acc-mllt transform/transform_2.mdl "
        "ark:transform/transform_feats.ark ark:transform/transform_ali.ark "
        "/tmp/mllt.acc\n";
    ParseOptions po(usage);
    bool binary = true;
    float max_fail_frac = 0.0f, rand_prune = 0.0f;
    SilenceWeightOptions sil;
    po.Register("binary", &binary, "Write output in binary mode");
    po.Register("max-fail-frac", &max_fail_frac,
                "Exit with success if at most this fraction of utterances "
                "failed");
    po.Register("rand-prune", &rand_prune,
                "Randomized pruning of posteriors below this value (unbiased; "
                "Kaldi's recipes use 0.25; 0 keeps every posterior)");
    sil.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    sil.Validate();
    const std::set<int32> sil_phones = sil.PhoneSet();
    TransitionModel trans_model;
    AmDiagGmm am;
    ReadGmmModel(po.GetArg(1), &trans_model, &am);
    const std::string feats_rspec = po.GetArg(2);
    SequentialBaseFloatMatrixReader feature_reader(feats_rspec);
    RandomAccessInt32VectorReader alignment_reader(po.GetArg(3));
    MlltAccs accs(am.Dim());
    accs.SetRandPrune(rand_prune, 0);
    int64 num_done = 0, num_err = 0;
    double tot_like = 0.0, frames = 0.0;
    std::vector<PdfFrames> groups;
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
      std::string error;
      if (!GroupFramesByPdf(trans_model, feats, alignment_reader.Value(key),
                            sil_phones, sil.silence_weight, &groups, &error)) {
        LK_WARN << "Skipping utterance " << key << ": " << error;
        ++num_err;
        continue;
      }
      for (const PdfFrames &g : groups) {
        tot_like += accs.AccumulateFromGmm(am.GetPdf(g.pdf), g.feats,
                                           &g.weights);
        frames += g.weights.cast<double>().sum();
      }
      ++num_done;
    }
    bool ok = feature_reader.Close();
    LK_LOG << "Done " << num_done << " files, " << num_err << " with errors.";
    LK_LOG << "Average log-likelihood per frame "
           << (frames > 0 ? tot_like / frames : 0.0) << " over " << frames
           << " frames; statistics count " << accs.beta() << ".";
    if (num_done == 0) LK_ERR << "No utterances accumulated";
    WriteKaldiObjectAtomic(po.GetArg(4), binary,
                           [&](std::ostream &os) { accs.Write(os, binary); });
    const int64 total = num_done + num_err;
    return (ok && num_err <= max_fail_frac * total) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
