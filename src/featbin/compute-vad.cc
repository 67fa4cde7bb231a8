// featbin/compute-vad.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "feat/voice-activity-detection.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Energy-based voice activity detection (Kaldi's compute-vad: same\n"
        "options, defaults and decisions).  Reads features whose column 0 is\n"
        "the log energy (compute-mfcc's default) and writes, per utterance, a\n"
        "vector with 1 for each voiced frame and 0 otherwise.  At the BSC rate\n"
        "(compute-mfcc --frame-rate=60) it marks the pauses where the mouth\n"
        "rests (bsc-postprocess --vad-rspecifier, bsc-eval-lips --vad-rspecifier).\n"
        "\n"
        "Usage: compute-vad [options] <feats-rspecifier> <vad-wspecifier>\n"
        "e.g.: compute-vad ark:kaldi/mfcc13.ark ark,t:-\n";
    ParseOptions po(usage);
    VadEnergyOptions opts;
    bool omit_unvoiced_utts = false;
    opts.Register(&po);
    po.Register("omit-unvoiced-utts", &omit_unvoiced_utts,
                "If true, do not write out voicing information for utterances "
                "that were judged 100% unvoiced.");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    SequentialBaseFloatMatrixReader reader(po.GetArg(1));
    BaseFloatVectorWriter writer(po.GetArg(2));
    int64 num_done = 0, num_err = 0, num_unvoiced = 0;
    double tot_length = 0.0, tot_voiced = 0.0;
    VectorF voiced;
    for (; !reader.Done(); reader.Next()) {
      const std::string key = reader.Key();
      const MatrixF &feats = reader.Value();
      if (feats.rows() == 0) {
        LK_WARN << "Empty feature matrix for utterance " << key;
        num_err++;
        continue;
      }
      try {
        ComputeVadEnergy(opts, feats, &voiced);
      } catch (const Error &e) {
        LK_WARN << "utterance " << key << ": " << e.message();
        num_err++;
        continue;
      }
      const double sum = voiced.cast<double>().sum();
      if (sum == 0.0) {
        LK_WARN << "No frames were judged voiced for utterance " << key;
        num_unvoiced++;
      } else {
        num_done++;
      }
      tot_voiced += sum;
      tot_length += voiced.size();
      if (!(omit_unvoiced_utts && sum == 0.0)) writer.Write(key, voiced);
    }
    bool ok = reader.Close() && writer.Close();
    LK_LOG << "Applied energy based voice activity detection; processed "
           << num_done << " utterances successfully; " << num_err
           << " had empty features or failed, and " << num_unvoiced
           << " were completely unvoiced.";
    if (tot_length > 0)
      LK_LOG << "Proportion of voiced frames was " << (tot_voiced / tot_length)
             << " over " << tot_length << " frames.";
    return (ok && num_err == 0 && num_done + num_unvoiced > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
