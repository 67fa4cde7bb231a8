// hmmbin/ali-to-pdf.cc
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
        "Convert alignments (transition-ids) to pdf ids (senones), one per "
        "frame.\n"
        "\n"
        "Usage: ali-to-pdf [options] <model> <alignments-rspecifier> "
        "<pdfs-wspecifier>\n"
        "e.g.: ali-to-pdf 0.mdl ark:ali_equal.ark ark,t:-\n";
    ParseOptions po(usage);
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    TransitionModel trans_model;
    ReadTransitionModel(po.GetArg(1), &trans_model);
    SequentialInt32VectorReader reader(po.GetArg(2));
    Int32VectorWriter writer(po.GetArg(3));
    int64 num_done = 0, num_err = 0;
    for (; !reader.Done(); reader.Next()) {
      const std::vector<int32> &ali = reader.Value();
      std::string error;
      if (!CheckAlignment(trans_model, ali, &error)) {
        LK_WARN << "Skipping utterance " << reader.Key() << ": " << error;
        ++num_err;
        continue;
      }
      std::vector<int32> pdfs(ali.size());
      for (size_t t = 0; t < ali.size(); ++t)
        pdfs[t] = trans_model.TransitionIdToPdf(ali[t]);
      writer.Write(reader.Key(), pdfs);
      ++num_done;
    }
    bool ok = reader.Close();
    ok = writer.Close() && ok;
    LK_LOG << "Converted " << num_done << " alignments to pdf sequences, "
           << num_err << " failed.";
    return (ok && num_done > 0 && num_err == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
