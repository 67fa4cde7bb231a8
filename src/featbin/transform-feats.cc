// featbin/transform-feats.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "feat/feature-functions.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Apply a linear (D' x D) or affine (D' x (D + 1), last column the\n"
        "offset) transform to features: one matrix from a file, or one per\n"
        "utterance (or per speaker with --utt2spk) from a table.\n"
        "\n"
        "Usage: transform-feats [options] "
        "(<transform-rspecifier>|<transform-rxfilename>) <feats-rspecifier> "
        "<feats-wspecifier>\n"
        "e.g.: transform-feats kaldi/inputs/affine_40x41.txt "
        "ark:kaldi/fbank40_hamming_10ms.ark ark:/dev/null\n";
    ParseOptions po(usage);
    std::string utt2spk_rspecifier;
    po.Register("utt2spk", &utt2spk_rspecifier,
                "rspecifier for utterance to speaker map");
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    const std::string trans_in = po.GetArg(1);
    std::string dummy;
    const bool table =
        ClassifyRspecifier(trans_in, &dummy, nullptr) != RspecifierType::kNone;
    MatrixF global;
    RandomAccessBaseFloatMatrixReader trans_reader;
    RandomAccessTokenReader utt2spk;
    if (table) {
      if (!trans_reader.Open(trans_in)) LK_ERR << "Cannot open " << trans_in;
      if (!utt2spk_rspecifier.empty() && !utt2spk.Open(utt2spk_rspecifier))
        LK_ERR << "Cannot open " << utt2spk_rspecifier;
    } else {
      if (!utt2spk_rspecifier.empty())
        LK_ERR << "--utt2spk only applies to transforms read from a table";
      ReadMatrixFile(trans_in, &global);
    }
    SequentialBaseFloatMatrixReader reader(po.GetArg(2));
    BaseFloatMatrixWriter writer(po.GetArg(3));
    int64 num_done = 0, num_failed = 0;
    MatrixF out;
    for (; !reader.Done(); reader.Next()) {
      const std::string &utt = reader.Key();
      try {
        if (table) {
          std::string key = utt;
          if (utt2spk.IsOpen()) {
            if (!utt2spk.HasKey(utt))
              LK_ERR << "No speaker for utterance " << utt;
            key = utt2spk.Value(utt);
          }
          if (!trans_reader.HasKey(key))
            LK_ERR << "No transform for " << key << " in " << trans_in;
          TransformFeats(trans_reader.Value(key), reader.Value(), &out);
        } else {
          TransformFeats(global, reader.Value(), &out);
        }
      } catch (const Error &e) {
        LK_WARN << "Utterance " << utt << ": " << e.message();
        num_failed++;
        continue;
      }
      writer.Write(utt, out);
      num_done++;
    }
    bool ok = reader.Close() && writer.Close();
    LK_LOG << "Transformed " << num_done << " feature matrices; "
           << num_failed << " with errors.";
    return (ok && num_failed == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
