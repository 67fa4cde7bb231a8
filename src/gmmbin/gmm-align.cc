// gmmbin/gmm-align.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>
#include <sstream>

#include "base/log.h"
#include "base/timer.h"
#include "gmm/gmm-train.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Forced alignment with a GMM-HMM: builds each utterance's graph from\n"
        "its transcript and the lexicon (optional silence between words),\n"
        "each HMM state with the pdf the tree gives it in its phone context\n"
        "(monophone or triphone trees), then Viterbi with --beam and, on\n"
        "failure, --retry-beam.\n"
        "\n"
        "Usage: gmm-align [options] <tree-in> <model-in> <lexicon-in> "
        "<features-rspecifier> <transcriptions-rspecifier> "
        "<alignments-wspecifier>\n"
        " <lexicon-in> is lang/phones/align_lexicon.int; transcriptions are "
        "word ids.\n"
        "e.g.: gmm-align --optional-silence=1 --beam=10 --retry-beam=40 "
        "--acoustic-scale=0.1 --self-loop-scale=0.1 tree 1.mdl "
        "lang/phones/align_lexicon.int ark:feats.ark ark:text.int ark,t:-\n";
    ParseOptions po(usage);
    TrainingGraphOptions graph_opts;
    AlignConfig align_config;
    float acoustic_scale = 1.0f, max_fail_frac = 0.0f;
    graph_opts.Register(&po);
    align_config.Register(&po);
    po.Register("acoustic-scale", &acoustic_scale,
                "Scaling factor for acoustic likelihoods");
    po.Register("max-fail-frac", &max_fail_frac,
                "Exit with success if at most this fraction of utterances "
                "failed");
    po.Read(argc, argv);
    if (po.NumArgs() != 6) {
      po.PrintUsage();
      return 1;
    }
    graph_opts.Validate();
    align_config.Validate();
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
    const std::string feats_rspec = po.GetArg(4);
    SequentialBaseFloatMatrixReader feature_reader(feats_rspec);
    RandomAccessInt32VectorReader transcript_reader(po.GetArg(5));
    Int32VectorWriter writer(po.GetArg(6));
    AlignTally tally;
    double graph_secs = 0.0;
    Timer timer;
    for (; !feature_reader.Done(); feature_reader.Next()) {
      const std::string &key = feature_reader.Key();
      const MatrixF &feats = feature_reader.Value();
      if (feats.cols() != am.Dim())
        LK_ERR << "Features for utterance " << key << " in " << feats_rspec
               << " have dimension " << feats.cols() << ", the model expects "
               << am.Dim();
      if (!transcript_reader.HasKey(key)) {
        LK_WARN << "No transcript for utterance " << key;
        tally.Fail();
        continue;
      }
      std::vector<int32> ali;
      double score;
      bool retried;
      std::string message;
      AlignStatus status = AlignUtterance(
          trans_model, tree, am, lexicon, graph_opts, align_config, acoustic_scale,
          feats, transcript_reader.Value(key), &ali, &score, &retried, &message,
          &graph_secs);
      if (tally.Record(key, status, retried, align_config.retry_beam,
                       message, score, feats.rows()))
        writer.Write(key, ali);
    }
    bool ok = feature_reader.Close();
    ok = writer.Close() && ok;
    double secs = timer.Elapsed();
std::ostringstream extra;
    extra << "; " << graph_secs << " s building graphs";
    LK_LOG << tally.Summary(secs, extra.str());
    return (ok && tally.Succeeded(max_fail_frac)) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
