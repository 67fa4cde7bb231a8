// utilbin/feat-to-len.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Write the number of frames of each matrix of a table, or print the\n"
        "total number of frames if no output is given.\n"
        "\n"
        "Usage: feat-to-len [options] <feat-rspecifier> [<len-wspecifier>]\n"
        "e.g.: feat-to-len ark:fbank40_hamming_10ms.ark ark,t:-\n";
    ParseOptions po(usage);
    po.Read(argc, argv);
    if (po.NumArgs() != 1 && po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    SequentialBaseFloatMatrixReader reader(po.GetArg(1));
    int64 n = 0, total = 0;
    bool ok = true;
    if (po.NumArgs() == 2) {
      Int32Writer writer(po.GetArg(2));
      for (; !reader.Done(); reader.Next(), ++n) {
        writer.Write(reader.Key(), reader.Value().rows());
        total += reader.Value().rows();
      }
      ok = writer.Close();
    } else {
      for (; !reader.Done(); reader.Next(), ++n) total += reader.Value().rows();
      std::cout << total << std::endl;
    }
    ok = reader.Close() && ok;
    LK_LOG << "Read " << n << " matrices, " << total << " frames in total.";
    return (ok && n > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
