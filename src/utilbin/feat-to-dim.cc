// utilbin/feat-to-dim.cc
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
        "Print the feature dimension: of the first matrix of a table (output\n"
        "is a wxfilename such as -), or of every matrix (output is a\n"
        "wspecifier such as ark,t:-).\n"
        "\n"
        "Usage: feat-to-dim [options] <feat-rspecifier> (<dim-wxfilename>|"
        "<dim-wspecifier>)\n"
        "e.g.: feat-to-dim ark:fbank40_hamming_10ms.ark -\n";
    ParseOptions po(usage);
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    std::string in = po.GetArg(1), out = po.GetArg(2), a, b;
    SequentialBaseFloatMatrixReader reader(in);
    if (ClassifyWspecifier(out, &a, &b, nullptr) != WspecifierType::kNone) {
      Int32Writer writer(out);
      int64 n = 0;
      for (; !reader.Done(); reader.Next(), ++n)
        writer.Write(reader.Key(), reader.Value().cols());
      bool ok = reader.Close();
      ok = writer.Close() && ok;
      return (ok && n > 0) ? 0 : 1;
    }
    if (reader.Done())
      LK_ERR << "No features in " << in << ": cannot tell the dimension";
    int32 dim = reader.Value().cols();
    Output o(out, false);
    o.Stream() << dim << "\n";
    if (!o.Close()) LK_ERR << "Failed to write " << PrintableWxfilename(out);
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
