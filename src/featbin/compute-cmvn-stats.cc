// featbin/compute-cmvn-stats.cc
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
        "Compute cepstral mean and variance normalization statistics, per\n"
        "utterance by default, or per speaker with --spk2utt, or over all\n"
        "input if the output is a file rather than a table.  Stats are a\n"
        "2 x (dim + 1) double matrix: sums and count, sums of squares.\n"
        "\n"
        "Usage: compute-cmvn-stats [options] <feats-rspecifier> "
        "(<stats-wspecifier>|<stats-wxfilename>)\n"
        "e.g.: compute-cmvn-stats ark:kaldi/mfcc13.ark ark:/dev/null\n";
    ParseOptions po(usage);
    std::string spk2utt_rspecifier;
    bool binary = true;
    po.Register("spk2utt", &spk2utt_rspecifier,
                "rspecifier for speaker to utterance-list map");
    po.Register("binary", &binary, "write in binary mode (applies only to "
                                   "global CMN/CVN)");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    const std::string feats = po.GetArg(1), out = po.GetArg(2);
    std::string dummy;
    int64 num_done = 0, num_failed = 0;
    const bool table_out =
        ClassifyWspecifier(out, &dummy, &dummy, nullptr) != WspecifierType::kNone;
    bool ok = true;
    if (!table_out) {
      if (!spk2utt_rspecifier.empty())
        LK_ERR << "--spk2utt needs a table (wspecifier) as output";
      SequentialBaseFloatMatrixReader reader(feats);
      MatrixD stats;
      for (; !reader.Done(); reader.Next(), num_done++) {
        const MatrixF &m = reader.Value();
        if (stats.size() == 0) stats = MatrixD::Zero(2, m.cols() + 1);
        if (m.cols() + 1 != stats.cols()) {
          LK_WARN << "Utterance " << reader.Key() << " has dimension "
                  << m.cols() << ", expected " << stats.cols() - 1;
          num_failed++;
          continue;
        }
        AccCmvnStats(m, &stats);
      }
      ok = reader.Close();
      if (stats.size() == 0) LK_ERR << "No features read from " << feats;
      WriteMatrixFile(out, binary, stats);
      LK_LOG << "Wrote global CMVN stats to " << PrintableWxfilename(out);
    } else if (spk2utt_rspecifier.empty()) {
      SequentialBaseFloatMatrixReader reader(feats);
      DoubleMatrixWriter writer(out);
      for (; !reader.Done(); reader.Next(), num_done++) {
        const MatrixF &m = reader.Value();
        MatrixD stats = MatrixD::Zero(2, m.cols() + 1);
        AccCmvnStats(m, &stats);
        writer.Write(reader.Key(), stats);
      }
      ok = reader.Close() && writer.Close();
    } else {
      SequentialTokenVectorReader spk2utt(spk2utt_rspecifier);
      RandomAccessBaseFloatMatrixReader reader(feats);
      DoubleMatrixWriter writer(out);
      for (; !spk2utt.Done(); spk2utt.Next()) {
        MatrixD stats;
        int32 n = 0;
        for (const std::string &utt : spk2utt.Value()) {
          if (!reader.HasKey(utt)) {
            LK_WARN << "Did not find features for utterance " << utt
                    << " of speaker " << spk2utt.Key();
            num_failed++;
            continue;
          }
          const MatrixF &m = reader.Value(utt);
          if (stats.size() == 0) stats = MatrixD::Zero(2, m.cols() + 1);
          if (m.cols() + 1 != stats.cols()) {
            LK_WARN << "Utterance " << utt << " has dimension " << m.cols()
                    << ", expected " << stats.cols() - 1;
            num_failed++;
            continue;
          }
          AccCmvnStats(m, &stats);
          n++;
          num_done++;
        }
        if (n == 0) {
          LK_WARN << "No stats accumulated for speaker " << spk2utt.Key();
          continue;
        }
        writer.Write(spk2utt.Key(), stats);
      }
      ok = spk2utt.Close() && writer.Close();
    }
    LK_LOG << "Done accumulating CMVN stats for " << num_done
           << " utterances; " << num_failed << " had errors.";
    return (ok && num_failed == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
