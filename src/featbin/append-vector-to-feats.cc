// featbin/append-vector-to-feats.cc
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
        "Append a vector to each row of the feature matrix of the same\n"
        "utterance (e.g. an i-vector or a speaker code).\n"
        "\n"
        "Usage: append-vector-to-feats <in-rspecifier1> <in-rspecifier2> "
        "<out-wspecifier>\n"
        "e.g.: append-vector-to-feats ark:kaldi/mfcc13.ark "
        "ark,t:feat/utt_vectors.txt ark:/dev/null\n";
    ParseOptions po(usage);
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    SequentialBaseFloatMatrixReader reader(po.GetArg(1));
    RandomAccessBaseFloatVectorReader vectors(po.GetArg(2));
    BaseFloatMatrixWriter writer(po.GetArg(3));
    int64 num_done = 0, num_failed = 0;
    MatrixF out;
    for (; !reader.Done(); reader.Next()) {
      const std::string &utt = reader.Key();
      if (!vectors.HasKey(utt)) {
        LK_WARN << "Could not find vector for utterance " << utt;
        num_failed++;
        continue;
      }
      const MatrixF &m = reader.Value();
      const VectorF &v = vectors.Value(utt);
      out.resize(m.rows(), m.cols() + v.size());
      out.leftCols(m.cols()) = m;
      out.rightCols(v.size()).rowwise() = v.transpose();
      writer.Write(utt, out);
      num_done++;
    }
    bool ok = reader.Close() && writer.Close();
    LK_LOG << "Done " << num_done << " utts, errors on " << num_failed;
    return (ok && num_failed == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
