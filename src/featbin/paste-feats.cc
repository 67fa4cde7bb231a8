// featbin/paste-feats.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>
#include <memory>

#include "base/log.h"
#include "feat/feature-functions.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Paste feature files (assuming they have about the same durations,\n"
        "see --length-tolerance), appending the features on each frame;\n"
        "the output has the length of the shortest input.\n"
        "\n"
        "Usage: paste-feats <in-rspecifier1> <in-rspecifier2> "
        "[<in-rspecifier3> ...] <out-wspecifier>\n"
        "e.g.: paste-feats ark:kaldi/mfcc13.ark ark:kaldi/mfcc13_cmvn.ark "
        "ark:/dev/null\n";
    ParseOptions po(usage);
    int32 length_tolerance = 0;
    po.Register("length-tolerance", &length_tolerance,
                "If length is different, trim as shortest up to a frame "
                " difference of length-tolerance, otherwise exclude segment.");
    po.Read(argc, argv);
    if (po.NumArgs() < 3) {
      po.PrintUsage();
      return 1;
    }
    SequentialBaseFloatMatrixReader first(po.GetArg(1));
    std::vector<std::unique_ptr<RandomAccessBaseFloatMatrixReader>> others;
    for (int i = 2; i < po.NumArgs(); i++)
      others.emplace_back(new RandomAccessBaseFloatMatrixReader(po.GetArg(i)));
    BaseFloatMatrixWriter writer(po.GetArg(po.NumArgs()));
    int64 num_done = 0, num_failed = 0;
    MatrixF out;
    for (; !first.Done(); first.Next()) {
      const std::string &key = first.Key();
      std::vector<const MatrixF *> mats = {&first.Value()};
      // Copies: a random-access value is valid only until the next lookup.
      std::vector<MatrixF> copies(others.size());
      bool missing = false;
      for (size_t i = 0; i < others.size(); i++) {
        if (!others[i]->HasKey(key)) {
          LK_WARN << "Missing utterance " << key << " in input "
                  << po.GetArg(i + 2);
          missing = true;
          break;
        }
        copies[i] = others[i]->Value(key);
      }
      if (missing) {
        num_failed++;
        continue;
      }
      for (const MatrixF &m : copies) mats.push_back(&m);
      try {
        PasteFeats(mats, length_tolerance, &out);
      } catch (const Error &e) {
        LK_WARN << "Utterance " << key << ": " << e.message();
        num_failed++;
        continue;
      }
      writer.Write(key, out);
      num_done++;
    }
    bool ok = first.Close() && writer.Close();
    LK_LOG << "Done " << num_done << " utts, errors on " << num_failed;
    return (ok && num_failed == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
