// treebin/sum-tree-stats.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "tree/tree-stats.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Sum decision-tree statistics (from acc-tree-stats jobs).\n"
        "\n"
        "Usage: sum-tree-stats [options] <stats-out> <stats-in1> "
        "[<stats-in2> ...]\n"
        "e.g.: sum-tree-stats /tmp/treeacc treeacc.1 treeacc.2\n";
    ParseOptions po(usage);
    bool binary = true;
    po.Register("binary", &binary, "Write output in binary mode");
    po.Read(argc, argv);
    if (po.NumArgs() < 2) {
      po.PrintUsage();
      return 1;
    }
    TreeStatsAccumulator acc;
    for (int i = 2; i <= po.NumArgs(); ++i) {
      BuildTreeStats stats;
      ReadTreeStatsFile(po.GetArg(i), &stats);
      acc.Add(stats, PrintableRxfilename(po.GetArg(i)));
    }
    BuildTreeStats sum;
    acc.Get(&sum);
    WriteTreeStatsFile(po.GetArg(1), binary, sum);
    LK_LOG << "Summed " << po.NumArgs() - 1 << " stats files: "
           << sum.size() << " events, " << SumStats(sum).Count() << " frames.";
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
