// treebin/build-tree.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>
#include <sstream>

#include "base/log.h"
#include "hmm/hmm-topology.h"
#include "tree/build-tree.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Build a decision tree that ties the states of context-dependent\n"
        "phones: greedy splitting of each root by the question with the\n"
        "largest likelihood gain (one diagonal Gaussian per leaf), then\n"
        "merging of the leaves of each root that cost little to merge.\n"
        "\n"
        "Usage: build-tree [options] <tree-stats-in> <roots-file> "
        "<questions-file> <topo-file> <tree-out>\n"
        "e.g.: build-tree --max-leaves=100 --thresh=50 treeacc roots.int "
        "questions.qst topo /tmp/tree\n";
    ParseOptions po(usage);
    bool binary = true;
    int32 context_width = 3;
    BuildTreeOptions opts;
    po.Register("binary", &binary, "Write output in binary mode");
    po.Register("context-width", &context_width,
                "Context window size [must match acc-tree-stats]");
    opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 5) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    if (opts.central_position >= context_width)
      LK_ERR << "--central-position=" << opts.central_position
             << " must be less than --context-width=" << context_width;
    BuildTreeStats stats;
    ReadTreeStatsFile(po.GetArg(1), &stats);
    std::vector<TreeRoot> roots;
    ReadRootsFile(po.GetArg(2), &roots);
    Questions questions;
    {
      bool b;
      Input in(po.GetArg(3), &b);
      try {
        questions.Read(in.Stream(), b);
      } catch (const Error &e) {
        LK_ERR << "Reading questions from " << PrintableRxfilename(po.GetArg(3))
               << ": " << e.message();
      }
    }
    HmmTopology topo;
    {
      bool b;
      Input in(po.GetArg(4), &b);
      topo.Read(in.Stream(), b);
    }
    std::vector<int32> num_pdf_classes(topo.GetPhones().back() + 1, 0);
    for (int32 p : topo.GetPhones()) num_pdf_classes[p] = topo.NumPdfClasses(p);
    for (size_t r = 0; r < roots.size(); ++r)
      for (int32 p : roots[r].phones)
        if (!topo.IsPhone(p))
          LK_ERR << "Roots file " << PrintableRxfilename(po.GetArg(2))
                 << " root " << r + 1 << " names phone " << p
                 << ", which is not in the topology " << po.GetArg(4);
    BuildTreeSummary summary;
    std::unique_ptr<EventMap> map =
        BuildTree(questions, roots, num_pdf_classes, stats, opts, &summary);
    for (const auto &r : summary.roots) {
      std::ostringstream phones;
      for (int32 p : r.phones) phones << ' ' << p;
      LK_VLOG(1) << "Root [" << phones.str() << " ]: " << r.num_leaves
                 << " leaves, " << r.count << " frames, gain " << r.gain;
    }
    int32 roots_split = 0;
    for (const auto &r : summary.roots) roots_split += r.gain > 0;
    LK_LOG << "Built a tree from " << summary.num_stub_leaves
           << " root leaves: " << summary.num_leaves_split
           << " leaves after splitting (gain " << summary.split_gain << ", "
           << (summary.total_count > 0 ? summary.split_gain / summary.total_count : 0.0)
           << " per frame over " << summary.total_count << " frames; "
           << roots_split << " of " << summary.roots.size()
           << " roots split; smallest split " << summary.smallest_split
           << "), " << summary.num_leaves << " after merging (objf change "
           << summary.cluster_change << ")";
    ContextDependency ctx(context_width, opts.central_position, std::move(map));
    WriteKaldiObjectAtomic(po.GetArg(5), binary,
                           [&](std::ostream &os) { ctx.Write(os, binary); });
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
