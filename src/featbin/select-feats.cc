// featbin/select-feats.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "feat/feature-functions.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Select certain dimensions of the feature file; think of it as the\n"
        "unix command cut -f ...  Columns are 0-based, ranges inclusive.\n"
        "\n"
        "Usage: select-feats <position-list> <feats-rspecifier> "
        "<feats-wspecifier>\n"
        "e.g.: select-feats 0-12,39 ark:kaldi/fbank40_hamming_10ms.ark "
        "ark:/dev/null\n";
    ParseOptions po(usage);
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    const std::vector<int32> cols = ParseColumnList(po.GetArg(1));
    SequentialBaseFloatMatrixReader reader(po.GetArg(2));
    BaseFloatMatrixWriter writer(po.GetArg(3));
    int64 num_done = 0, num_failed = 0;
    MatrixF out;
    for (; !reader.Done(); reader.Next()) {
      try {
        SelectColumns(reader.Value(), cols, &out);
      } catch (const Error &e) {
        LK_WARN << "Utterance " << reader.Key() << ": " << e.message();
        num_failed++;
        continue;
      }
      writer.Write(reader.Key(), out);
      num_done++;
    }
    bool ok = reader.Close() && writer.Close();
    LK_LOG << "Selected " << cols.size() << " dimensions of " << num_done
           << " feature matrices; " << num_failed << " failed.";
    return (ok && num_failed == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
