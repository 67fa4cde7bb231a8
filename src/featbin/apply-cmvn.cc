// featbin/apply-cmvn.cc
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
        "Apply cepstral mean and (optionally) variance normalization, per\n"
        "utterance, per speaker (--utt2spk), or with one set of stats read\n"
        "from a single file.\n"
        "\n"
        "Usage: apply-cmvn [options] "
        "(<cmvn-stats-rspecifier>|<cmvn-stats-rxfilename>) "
        "<feats-rspecifier> <feats-wspecifier>\n"
        "e.g.: apply-cmvn ark:kaldi/cmvn_stats_mfcc13.ark "
        "ark:kaldi/mfcc13.ark ark:/dev/null\n";
    ParseOptions po(usage);
    std::string utt2spk_rspecifier;
    bool norm_vars = false, norm_means = true;
    po.Register("utt2spk", &utt2spk_rspecifier,
                "rspecifier for utterance to speaker map");
    po.Register("norm-vars", &norm_vars, "If true, normalize variances.");
    po.Register("norm-means", &norm_means,
                "You can set this to false to turn off mean normalization. "
                "Note, the same can be achieved by using 'fake' CMVN stats; "
                "setting the --norm-means option to false is more efficient "
                "and can be used in combination with --norm-vars=false.");
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    if (norm_vars && !norm_means)
      LK_ERR << "You cannot normalize the variance but not the mean.";
    const std::string stats_in = po.GetArg(1);
    std::string dummy;
    const bool table_stats =
        ClassifyRspecifier(stats_in, &dummy, nullptr) != RspecifierType::kNone;
    MatrixD global;
    RandomAccessDoubleMatrixReader stats_reader;
    RandomAccessTokenReader utt2spk;
    if (table_stats) {
      if (!stats_reader.Open(stats_in)) LK_ERR << "Cannot open " << stats_in;
      if (!utt2spk_rspecifier.empty() && !utt2spk.Open(utt2spk_rspecifier))
        LK_ERR << "Cannot open " << utt2spk_rspecifier;
    } else {
      if (!utt2spk_rspecifier.empty())
        LK_ERR << "--utt2spk only applies to stats read from a table";
      ReadMatrixFile(stats_in, &global);
    }
    SequentialBaseFloatMatrixReader reader(po.GetArg(2));
    BaseFloatMatrixWriter writer(po.GetArg(3));
    int64 num_done = 0, num_failed = 0;
    for (; !reader.Done(); reader.Next()) {
      const std::string &utt = reader.Key();
      MatrixF feats = reader.Value();
      try {
        if (norm_means) {
          if (table_stats) {
            std::string key = utt;
            if (utt2spk.IsOpen()) {
              if (!utt2spk.HasKey(utt))
                LK_ERR << "No speaker for utterance " << utt << " in "
                       << utt2spk_rspecifier;
              key = utt2spk.Value(utt);
            }
            if (!stats_reader.HasKey(key))
              LK_ERR << "No CMVN stats for " << key << " in " << stats_in;
            ApplyCmvn(stats_reader.Value(key), norm_vars, &feats);
          } else {
            ApplyCmvn(global, norm_vars, &feats);
          }
        }
      } catch (const Error &e) {
        LK_WARN << "Utterance " << utt << ": " << e.message();
        num_failed++;
        continue;
      }
      writer.Write(utt, feats);
      num_done++;
    }
    bool ok = reader.Close() && writer.Close();
    LK_LOG << "Applied cepstral mean " << (norm_vars ? "and variance " : "")
           << "normalization to " << num_done << " utterances, errors on "
           << num_failed;
    return (ok && num_failed == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
