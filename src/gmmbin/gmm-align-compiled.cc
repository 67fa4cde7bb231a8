// gmmbin/gmm-align-compiled.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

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
        "Forced alignment with a GMM-HMM on graphs from compile-train-graphs:\n"
        "the model's transition probabilities are added to each graph\n"
        "(--transition-scale, --self-loop-scale), then Viterbi with --beam\n"
        "and, on failure, --retry-beam.\n"
        "\n"
        "Usage: gmm-align-compiled [options] <model-in> <graphs-rspecifier> "
        "<features-rspecifier> <alignments-wspecifier>\n"
        "e.g.: gmm-align-compiled --beam=10 --retry-beam=40 "
        "--acoustic-scale=0.1 --self-loop-scale=0.1 tri/1.mdl "
        "ark:tri/graphs.ark ark:feats.ark ark,t:-\n";
    ParseOptions po(usage);
    AlignConfig align_config;
    float acoustic_scale = 1.0f, transition_scale = 1.0f,
          self_loop_scale = 1.0f, max_fail_frac = 0.0f;
    align_config.Register(&po);
    po.Register("acoustic-scale", &acoustic_scale,
                "Scaling factor for acoustic likelihoods");
    po.Register("transition-scale", &transition_scale,
                "Scale on transition log-probabilities (not self-loops)");
    po.Register("self-loop-scale", &self_loop_scale,
                "Scale on self-loop log-probabilities (and on the "
                "corresponding log(1 - p(self-loop)) of other transitions)");
    po.Register("max-fail-frac", &max_fail_frac,
                "Exit with success if at most this fraction of utterances "
                "failed");
    po.Read(argc, argv);
    if (po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    align_config.Validate();
    if (!(transition_scale >= 0.0f) || !(self_loop_scale >= 0.0f))
      LK_ERR << "--transition-scale and --self-loop-scale must be >= 0";
    TransitionModel trans_model;
    AmDiagGmm am;
    ReadGmmModel(po.GetArg(1), &trans_model, &am);
    SequentialTableReader<AlignGraphHolder> graph_reader(po.GetArg(2));
    const std::string feats_rspec = po.GetArg(3);
    RandomAccessBaseFloatMatrixReader feature_reader(feats_rspec);
    Int32VectorWriter writer(po.GetArg(4));
    AlignTally tally;
    Timer timer;
    for (; !graph_reader.Done(); graph_reader.Next()) {
      const std::string &key = graph_reader.Key();
      if (!feature_reader.HasKey(key)) {
        LK_WARN << "No features for utterance " << key;
        tally.Fail();
        continue;
      }
      const MatrixF &feats = feature_reader.Value(key);
      if (feats.cols() != am.Dim())
        LK_ERR << "Features for utterance " << key << " in " << feats_rspec
               << " have dimension " << feats.cols() << ", the model expects "
               << am.Dim();
      AlignGraph graph = graph_reader.Value();
      std::string message;
      if (!CheckAlignGraph(graph, trans_model, am.NumPdfs(), &message)) {
        LK_WARN << "Skipping utterance " << key << ": " << message;
        tally.Fail();
        continue;
      }
      AddTransitionWeights(trans_model, transition_scale, self_loop_scale,
                           &graph);
      std::vector<int32> ali;
      double score;
      bool retried;
      AlignStatus status =
          AlignCompiledUtterance(graph, am, align_config, acoustic_scale, feats,
                                 &ali, &score, &retried, &message);
      if (tally.Record(key, status, retried, align_config.retry_beam,
                       message, score, feats.rows()))
        writer.Write(key, ali);
    }
    bool ok = graph_reader.Close();
    ok = writer.Close() && ok;
    double secs = timer.Elapsed();
LK_LOG << tally.Summary(secs);
    return (ok && tally.Succeeded(max_fail_frac)) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
