// utilbin/copy-vector.cc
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
        "Copy float vectors (tables or single files), converting between\n"
        "binary and text.\n"
        "\n"
        "Usage: copy-vector [options] <vector-rspecifier> <vector-wspecifier>\n"
        " or:   copy-vector [options] <vector-rxfilename> <vector-wxfilename>\n"
        "e.g.: copy-vector ark:float_vector.ark ark,t:-\n";
    ParseOptions po(usage);
    bool binary = true;
    BaseFloat scale = 1.0;
    po.Register("binary", &binary, "Binary output, for single-file mode");
    po.Register("scale", &scale, "Multiply every element by this");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    std::string in = po.GetArg(1), out = po.GetArg(2), dummy;
    if (ClassifyRspecifier(in, &dummy, nullptr) == RspecifierType::kNone) {
      VectorF v;
      ReadVectorFile(in, &v);
      if (scale != 1.0) v *= scale;
      WriteVectorFile(out, binary, v);
      LK_LOG << "Copied vector of dimension " << v.size() << ".";
      return 0;
    }
    SequentialBaseFloatVectorReader reader(in);
    BaseFloatVectorWriter writer(out);
    int64 num_done = 0;
    for (; !reader.Done(); reader.Next(), ++num_done) {
      if (scale != 1.0) reader.Value() *= scale;
      writer.Write(reader.Key(), reader.Value());
    }
    bool ok = reader.Close();
    ok = writer.Close() && ok;
    LK_LOG << "Copied " << num_done << " vectors.";
    return (ok && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
