// utilbin/copy-int-vector.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Copy tables of int32 vectors (e.g. alignments), converting between\n"
        "binary and text.\n"
        "\n"
        "Usage: copy-int-vector [options] <vector-rspecifier> "
        "<vector-wspecifier>\n"
        "e.g.: copy-int-vector ark:ali_tiny.ark ark,t:-\n";
    ParseOptions po(usage);
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    SequentialInt32VectorReader reader(po.GetArg(1));
    Int32VectorWriter writer(po.GetArg(2));
    int64 num_done = 0;
    for (; !reader.Done(); reader.Next(), ++num_done)
      writer.Write(reader.Key(), reader.Value());
    bool ok = reader.Close();
    ok = writer.Close() && ok;
    LK_LOG << "Copied " << num_done << " int32 vectors.";
    return (ok && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
