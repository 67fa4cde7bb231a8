// treebin/cluster-phones.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "tree/build-tree.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"
#include "util/text-utils.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Cluster phone sets top down (two-way likelihood-based k-means on the\n"
        "pooled tree statistics) and write every cluster formed as a question\n"
        "(a list of phones per line), Kaldi's automatic question generation.\n"
        "\n"
        "Usage: cluster-phones [options] <tree-stats-in> "
        "<phone-sets-rxfilename> <clustered-phones-out>\n"
        "e.g.: cluster-phones treeacc sets.int /tmp/questions.int\n";
    ParseOptions po(usage);
    std::string pdf_class_list = "1";
    int32 central_position = 1, context_width = 3;
    po.Register("pdf-class-list", &pdf_class_list,
                "Colon-separated pdf classes whose statistics are pooled");
    po.Register("central-position", &central_position,
                "Central position in the phone context window [must match "
                "acc-tree-stats]");
    po.Register("context-width", &context_width,
                "Context window size [must match acc-tree-stats]");
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    if (central_position < 0 || central_position >= context_width)
      LK_ERR << "--central-position must be in [0, " << context_width
             << "), got " << central_position;
    std::vector<int32> pdf_classes;
    {
      std::vector<std::string> f;
      SplitStringToVector(pdf_class_list, ":", false, &f);
      for (const auto &s : f) {
        int32 c;
        if (!ConvertStringToInteger(s, &c) || c < 0)
          LK_ERR << "Bad --pdf-class-list '" << pdf_class_list
                 << "' (expected pdf classes separated by colons)";
        pdf_classes.push_back(c);
      }
      if (pdf_classes.empty()) LK_ERR << "Empty --pdf-class-list";
      std::sort(pdf_classes.begin(), pdf_classes.end());
    }
    BuildTreeStats stats;
    ReadTreeStatsFile(po.GetArg(1), &stats);
    std::vector<std::vector<int32>> sets, questions;
    ReadIntegerSets(po.GetArg(2), &sets);
    if (sets.empty()) LK_ERR << "No phone sets in " << PrintableRxfilename(po.GetArg(2));
    AutomaticallyObtainQuestions(stats, sets, pdf_classes, central_position,
                                 &questions);
    WriteIntegerSets(po.GetArg(3), questions);
    LK_LOG << "Wrote " << questions.size() << " questions from " << sets.size()
           << " phone sets to " << PrintableWxfilename(po.GetArg(3));
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
