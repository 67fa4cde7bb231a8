// featbin/compute-mfcc.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "feat/compute-features.h"
#include "feat/feature-mfcc.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Create MFCC features from audio (Kaldi's compute-mfcc-feats: same\n"
        "options, defaults and numbers), plus --resample and --frame-rate.\n"
        "\n"
        "Usage: compute-mfcc [options] <wav-rspecifier> <feats-wspecifier>\n"
        "e.g.: compute-mfcc --dither=0 scp:wav/wav.scp ark:/dev/null\n";
    ParseOptions po(usage);
    MfccOptions mfcc_opts;
    FeatureTableOptions table_opts;
    mfcc_opts.Register(&po);
    table_opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    MfccComputer mfcc(mfcc_opts);
    return FeatureTableExitStatus(ComputeFeatureTable(
        &mfcc, table_opts, po.GetArg(1), po.GetArg(2)));
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
