// gmmbin/compile-train-graphs.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "gmm/am-diag-gmm.h"
#include "hmm/training-graph.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Build the alignment graph of each utterance from its transcript and\n"
        "the lexicon (all pronunciations, optional silence between words),\n"
        "each HMM state with the pdf the tree gives it in its phone context,\n"
        "and write the graphs for gmm-align-compiled.  As in Kaldi, the\n"
        "transition probabilities are left out by default (scales 0) and\n"
        "added at alignment time, so the graphs serve every training pass.\n"
        "\n"
        "Usage: compile-train-graphs [options] <tree-in> <model-in> "
        "<lexicon-in> <transcriptions-rspecifier> <graphs-wspecifier>\n"
        " <lexicon-in> is lang/phones/align_lexicon.int; transcriptions are "
        "word ids.\n"
        "e.g.: compile-train-graphs --optional-silence=1 tri/tree tri/1.mdl "
        "lang/phones/align_lexicon.int ark:text.int ark:/tmp/graphs.ark\n";
    ParseOptions po(usage);
    TrainingGraphOptions graph_opts;
    graph_opts.transition_scale = 0.0f;
    graph_opts.self_loop_scale = 0.0f;
    float max_fail_frac = 0.0f;
    graph_opts.Register(&po);
    po.Register("max-fail-frac", &max_fail_frac,
                "Exit with success if at most this fraction of utterances "
                "failed");
    po.Read(argc, argv);
    if (po.NumArgs() != 5) {
      po.PrintUsage();
      return 1;
    }
    graph_opts.Validate();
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
    SequentialInt32VectorReader transcript_reader(po.GetArg(4));
    TableWriter<AlignGraphHolder> writer(po.GetArg(5));
    int64 num_done = 0, num_err = 0, nodes = 0, arcs = 0;
    for (; !transcript_reader.Done(); transcript_reader.Next()) {
      const std::string &key = transcript_reader.Key();
      AlignGraph graph;
      std::string error;
      if (!BuildTrainingGraph(trans_model, &tree, lexicon,
                              transcript_reader.Value(), graph_opts, &graph,
                              &error)) {
        LK_WARN << "Skipping utterance " << key << ": " << error;
        ++num_err;
        continue;
      }
      nodes += graph.NumNodes();
      for (const auto &a : graph.arcs) arcs += static_cast<int64>(a.size());
      writer.Write(key, graph);
      ++num_done;
    }
    bool ok = transcript_reader.Close();
    ok = writer.Close() && ok;
    LK_LOG << "Compiled " << num_done << " graphs, failed for " << num_err
           << "; " << nodes << " nodes and " << arcs << " arcs in all.";
    bool within = num_err <= max_fail_frac * (num_done + num_err);
    return (ok && num_done > 0 && within) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
