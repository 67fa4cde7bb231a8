// gmmbin/align-equal.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "gmm/am-diag-gmm.h"
#include "hmm/training-graph.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Write equally spaced alignments of utterances (the first alignment of\n"
        "flat-start training): the first pronunciation of each word, silence\n"
        "at both ends with --optional-silence, frames shared equally between\n"
        "the HMM states.\n"
        "The graph is built from the lexicon here (no compiled graphs).\n"
        "\n"
        "Usage: align-equal [options] <tree-in> <model-in> <lexicon-in> "
        "<features-rspecifier> <transcriptions-rspecifier> "
        "<alignments-wspecifier>\n"
        " <lexicon-in> is lang/phones/align_lexicon.int; transcriptions are "
        "word ids.\n"
        "e.g.: align-equal --optional-silence=1 tree 0.mdl lang/phones/align_lexicon.int "
        "ark:feats.ark ark:text.int ark,t:-\n";
    ParseOptions po(usage);
    float max_fail_frac = 0.0f;
    int32 silence_phone = 0;
    po.Register("optional-silence", &silence_phone,
                "Phone id of silence, put at the start and end of each "
                "utterance (e.g. lang/phones/optional_silence.int); 0: none");
    po.Register("max-fail-frac", &max_fail_frac,
                "Exit with success if at most this fraction of utterances "
                "failed");
    po.Read(argc, argv);
    if (po.NumArgs() != 6) {
      po.PrintUsage();
      return 1;
    }
    ContextDependency tree;
    ReadContextDependency(po.GetArg(1), &tree);
    TransitionModel trans_model;
    AmDiagGmm am;
    ReadGmmModel(po.GetArg(2), &trans_model, &am);
    if (tree.NumPdfs() != am.NumPdfs())
      LK_ERR << "The tree " << po.GetArg(1) << " has " << tree.NumPdfs()
             << " pdfs, the model " << am.NumPdfs();
    Lexicon lexicon;
    lexicon.Read(po.GetArg(3));
    SequentialBaseFloatMatrixReader feature_reader(po.GetArg(4));
    RandomAccessInt32VectorReader transcript_reader(po.GetArg(5));
    Int32VectorWriter writer(po.GetArg(6));
    int64 num_done = 0, num_err = 0;
    for (; !feature_reader.Done(); feature_reader.Next()) {
      const std::string &key = feature_reader.Key();
      if (!transcript_reader.HasKey(key)) {
        LK_WARN << "No transcript for utterance " << key;
        ++num_err;
        continue;
      }
      std::vector<int32> ali;
      std::string error;
      int32 num_frames = static_cast<int32>(feature_reader.Value().rows());
      if (!EqualAlign(trans_model, &tree, lexicon, transcript_reader.Value(key),
                      num_frames, silence_phone, &ali, &error)) {
        LK_WARN << "Skipping utterance " << key << ": " << error;
        ++num_err;
        continue;
      }
      writer.Write(key, ali);
      ++num_done;
    }
    bool ok = feature_reader.Close();
    ok = writer.Close() && ok;
    LK_LOG << "Done " << num_done << " utterances, failed for " << num_err;
    int64 total = num_done + num_err;
    bool within = num_err <= max_fail_frac * total;
    return (ok && num_done > 0 && within) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
