// featbin/compute-lmfb.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "feat/compute-features.h"
#include "feat/feature-fbank.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Create log mel filterbank features from audio (Kaldi's\n"
        "compute-fbank-feats: same options, defaults and numbers), plus\n"
        "--resample and --frame-rate (exact frame rates for video).\n"
        "\n"
        "Usage: compute-lmfb [options] <wav-rspecifier> <feats-wspecifier>\n"
        "e.g.: compute-lmfb --num-mel-bins=40 --window-type=hamming "
        "--dither=0 scp:wav/wav.scp ark:/dev/null\n";
    ParseOptions po(usage);
    FbankOptions fbank_opts;
    FeatureTableOptions table_opts;
    fbank_opts.Register(&po);
    table_opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    FbankComputer fbank(fbank_opts);
    return FeatureTableExitStatus(ComputeFeatureTable(
        &fbank, table_opts, po.GetArg(1), po.GetArg(2)));
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
