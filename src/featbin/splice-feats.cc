// featbin/splice-feats.cc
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
        "Splice features with left and right context (e.g. prior to LDA);\n"
        "frames beyond the edges repeat the first or last frame.\n"
        "\n"
        "Usage: splice-feats [options] <feature-rspecifier> "
        "<feature-wspecifier>\n"
        "e.g.: splice-feats --left-context=10 --right-context=10 "
        "ark:kaldi/fbank40_hamming_10ms.ark ark:/dev/null\n";
    ParseOptions po(usage);
    int32 left = 4, right = 4;
    po.Register("left-context", &left, "Number of frames of left context");
    po.Register("right-context", &right, "Number of frames of right context");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    if (left < 0 || right < 0)
      LK_ERR << "--left-context and --right-context must be >= 0";
    SequentialBaseFloatMatrixReader reader(po.GetArg(1));
    BaseFloatMatrixWriter writer(po.GetArg(2));
    int64 num_done = 0;
    MatrixF out;
    for (; !reader.Done(); reader.Next(), num_done++) {
      SpliceFrames(reader.Value(), left, right, &out);
      writer.Write(reader.Key(), out);
    }
    bool ok = reader.Close() && writer.Close();
    LK_LOG << "Spliced " << num_done << " feature matrices.";
    return (ok && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
