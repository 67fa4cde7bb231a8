// featbin/subsample-feats.cc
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
        "Sub-samples features by taking every n'th frame; with negative n,\n"
        "repeats each frame -n times.\n"
        "\n"
        "Usage: subsample-feats [options] <in-rspecifier> <out-wspecifier>\n"
        "e.g.: subsample-feats --n=3 ark:kaldi/fbank40_hamming_10ms.ark "
        "ark:/dev/null\n";
    ParseOptions po(usage);
    int32 n = 1, offset = 0;
    po.Register("n", &n, "Take every n'th feature, for this value of n "
                         "(negative: repeat each frame -n times)");
    po.Register("offset", &offset, "Start with the feature with this offset, "
                                   "then take every n'th.");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    if (n == 0) LK_ERR << "--n must not be 0";
    if (offset < 0) LK_ERR << "--offset must be >= 0";
    SequentialBaseFloatMatrixReader reader(po.GetArg(1));
    BaseFloatMatrixWriter writer(po.GetArg(2));
    int64 num_done = 0, num_failed = 0;
    MatrixF out;
    for (; !reader.Done(); reader.Next()) {
      SubsampleFeats(reader.Value(), n, offset, &out);
      if (out.rows() == 0) {
        LK_WARN << "For utterance " << reader.Key()
                << ", output would have no rows, producing no output.";
        num_failed++;
        continue;
      }
      writer.Write(reader.Key(), out);
      num_done++;
    }
    bool ok = reader.Close() && writer.Close();
    LK_LOG << "Processed " << num_done << " feature matrices; " << num_failed
           << " with errors.";
    return (ok && num_failed == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
