// transformbin/acc-lda.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "hmm/alignment-utils.h"
#include "matrix/table-types.h"
#include "transform/lda-estimate.h"
#include "transform/transform-common.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Accumulate LDA statistics (per-pdf counts and sums, total scatter)\n"
        "from alignments: each frame's class is the pdf of its transition-id.\n"
        "Only the transition model of <model-in> is read, so the features may\n"
        "have any dimension (e.g. spliced).\n"
        "\n"
        "Usage: acc-lda [options] <model-in> <features-rspecifier> "
        "<alignments-rspecifier> <lda-acc-out>\n"
        "e.g.: acc-lda transform/transform_1.mdl 'ark:splice-feats "
        "--left-context=1 --right-context=1 ark:transform/transform_feats.ark "
        "ark:- |' ark:transform/transform_ali.ark /tmp/lda.acc\n";
    ParseOptions po(usage);
    bool binary = true;
    float max_fail_frac = 0.0f;
    SilenceWeightOptions sil;
    po.Register("binary", &binary, "Write output in binary mode");
    po.Register("max-fail-frac", &max_fail_frac,
                "Exit with success if at most this fraction of utterances "
                "failed");
    sil.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    sil.Validate();
    const std::set<int32> sil_phones = sil.PhoneSet();
    TransitionModel trans_model;
    ReadTransitionModel(po.GetArg(1), &trans_model);
    const std::string feats_rspec = po.GetArg(2);
    SequentialBaseFloatMatrixReader feature_reader(feats_rspec);
    RandomAccessInt32VectorReader alignment_reader(po.GetArg(3));
    LdaAccs accs;
    int64 num_done = 0, num_err = 0;
    std::vector<PdfFrames> groups;
    for (; !feature_reader.Done(); feature_reader.Next()) {
      const std::string &key = feature_reader.Key();
      const MatrixF &feats = feature_reader.Value();
      if (accs.Dim() == 0) accs.Init(trans_model.NumPdfs(), feats.cols());
      if (feats.cols() != accs.Dim())
        LK_ERR << "Features for utterance " << key << " in " << feats_rspec
               << " have dimension " << feats.cols()
               << ", earlier utterances " << accs.Dim();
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
      for (const PdfFrames &g : groups)
        accs.Accumulate(g.feats, g.pdf, &g.weights);
      ++num_done;
    }
    bool ok = feature_reader.Close();
    LK_LOG << "Done " << num_done << " files, " << num_err
           << " with errors; total count " << accs.TotalCount()
           << " over " << accs.NumClasses() << " classes, dimension "
           << accs.Dim() << ".";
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
