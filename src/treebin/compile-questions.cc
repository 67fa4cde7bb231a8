// treebin/compile-questions.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <algorithm>
#include <iostream>

#include "base/log.h"
#include "hmm/hmm-topology.h"
#include "tree/build-tree.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Compile the questions of decision-tree building: the phone questions\n"
        "(one set per line) for every context position, and questions about\n"
        "the pdf class ({0}, {0,1}, ...) from the topology.\n"
        "\n"
        "Usage: compile-questions [options] <topo> <questions-text-in> "
        "<questions-out>\n"
        "e.g.: compile-questions topo questions.int /tmp/questions.qst\n";
    ParseOptions po(usage);
    bool binary = true;
    int32 context_width = 3, central_position = 1;
    po.Register("binary", &binary, "Write output in binary mode");
    po.Register("context-width", &context_width,
                "Context window size [must match acc-tree-stats]");
    po.Register("central-position", &central_position,
                "Central position in the phone context window [must match "
                "acc-tree-stats]");
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    if (context_width < 1 || central_position < 0 ||
        central_position >= context_width)
      LK_ERR << "Bad --context-width=" << context_width
             << " --central-position=" << central_position;
    HmmTopology topo;
    {
      bool b;
      Input in(po.GetArg(1), &b);
      topo.Read(in.Stream(), b);
    }
    std::vector<std::vector<int32>> qs;
    ReadIntegerSets(po.GetArg(2), &qs);
    if (qs.empty()) LK_ERR << "No questions in " << PrintableRxfilename(po.GetArg(2));
    std::vector<int32> seen;
    for (auto &q : qs) {
      std::sort(q.begin(), q.end());
      if (std::adjacent_find(q.begin(), q.end()) != q.end())
        LK_ERR << "A question in " << PrintableRxfilename(po.GetArg(2))
               << " names a phone twice (phone " << *std::adjacent_find(q.begin(), q.end())
               << ")";
      for (int32 p : q) {
        if (!topo.IsPhone(p))
          LK_ERR << "Questions in " << PrintableRxfilename(po.GetArg(2))
                 << " ask about phone " << p << ", which is not in the topology "
                 << po.GetArg(1);
        seen.push_back(p);
      }
    }
    {
      std::vector<std::vector<int32>> unique_qs(qs);
      std::sort(unique_qs.begin(), unique_qs.end());
      size_t n = std::unique(unique_qs.begin(), unique_qs.end()) - unique_qs.begin();
      if (n != qs.size())
        LK_WARN << qs.size() - n << " duplicate questions in "
                << PrintableRxfilename(po.GetArg(2)) << " (removed)";
    }
    std::sort(seen.begin(), seen.end());
    seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
    if (seen.size() != topo.GetPhones().size())
      LK_WARN << "The questions ask about " << seen.size() << " of the "
              << topo.GetPhones().size() << " phones of the topology";
    int32 max_classes = 0;
    for (int32 p : topo.GetPhones())
      max_classes = std::max(max_classes, topo.NumPdfClasses(p));
    Questions q = CompileQuestions(qs, context_width, max_classes);
    WriteKaldiObjectAtomic(po.GetArg(3), binary,
                           [&](std::ostream &os) { q.Write(os, binary); });
    LK_LOG << "Wrote " << q.QuestionsOf(0).size() << " phone questions for "
           << context_width << " positions and "
           << q.QuestionsOf(kPdfClass).size()
           << " pdf-class questions (max " << max_classes << " pdf classes)";
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
