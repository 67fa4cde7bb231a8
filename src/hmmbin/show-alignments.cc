// hmmbin/show-alignments.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "hmm/alignment-utils.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Display alignments: per utterance, the transition-ids grouped by\n"
        "phone, and the phone names under them.\n"
        "\n"
        "Usage: show-alignments [options] <phone-syms> <model> "
        "<alignments-rspecifier>\n"
        "e.g.: show-alignments lang/phones.txt 1.mdl ark:ali_1.ark\n";
    ParseOptions po(usage);
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    std::map<int32, std::string> phones;
    ReadSymbolTable(po.GetArg(1), &phones);
    TransitionModel trans_model;
    ReadTransitionModel(po.GetArg(2), &trans_model);
    SequentialInt32VectorReader reader(po.GetArg(3));
    int64 num_done = 0, num_err = 0;
    for (; !reader.Done(); reader.Next()) {
      std::string error;
      if (!CheckAlignment(trans_model, reader.Value(), &error)) {
        LK_WARN << "Skipping utterance " << reader.Key() << ": " << error;
        ++num_err;
        continue;
      }
      std::cout << FormatAlignment(trans_model, phones, reader.Key(),
                                   reader.Value());
      ++num_done;
    }
    bool ok = reader.Close();
    std::cout.flush();
    LK_LOG << "Shown " << num_done << " alignments, " << num_err << " failed.";
    return (ok && std::cout.good() && num_done > 0 && num_err == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
