// featbin/add-deltas.cc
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
        "Add deltas (typically to raw mfcc or plp features)\n"
        "\n"
        "Usage: add-deltas [options] <feats-rspecifier> <feats-wspecifier>\n"
        "e.g.: add-deltas ark:kaldi/mfcc13.ark ark:/dev/null\n";
    ParseOptions po(usage);
    DeltaFeaturesOptions opts;
    int32 truncate = 0;
    opts.Register(&po);
    po.Register("truncate", &truncate,
                "If nonzero, first truncate features to this dimension.");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    SequentialBaseFloatMatrixReader reader(po.GetArg(1));
    BaseFloatMatrixWriter writer(po.GetArg(2));
    int64 num_done = 0, num_failed = 0;
    MatrixF out;
    for (; !reader.Done(); reader.Next()) {
      const MatrixF &in = reader.Value();
      if (in.rows() == 0) {
        LK_WARN << "Empty feature matrix for utterance " << reader.Key();
        num_failed++;
        continue;
      }
      if (truncate > 0) {
        if (truncate > in.cols()) {
          LK_WARN << "Utterance " << reader.Key() << " has dimension "
                  << in.cols() << ", below --truncate=" << truncate;
          num_failed++;
          continue;
        }
        ComputeDeltas(opts, in.leftCols(truncate), &out);
      } else {
        ComputeDeltas(opts, in, &out);
      }
      writer.Write(reader.Key(), out);
      num_done++;
    }
    bool ok = reader.Close() && writer.Close();
    LK_LOG << "Added deltas to " << num_done << " feature matrices, "
           << num_failed << " failed.";
    return (ok && num_failed == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
