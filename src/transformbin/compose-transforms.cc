// transformbin/compose-transforms.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "matrix/table-types.h"
#include "transform/transform-common.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Compose linear or affine feature transforms: C = A B, so B is applied\n"
        "to the features first.  If A is affine (one column more than B has\n"
        "rows), B is extended by the row [0 ... 0 1]; with --b-is-affine its\n"
        "last column is taken as B's offset, otherwise B gets a zero offset.\n"
        "Each of A and B is a single matrix (rxfilename) or a table\n"
        "(rspecifier); if either is a table the output is a table.\n"
        "\n"
        "Usage: compose-transforms [options] <a-rxfilename|a-rspecifier> "
        "<b-rxfilename|b-rspecifier> <wxfilename|wspecifier>\n"
        "e.g.: compose-transforms transform/transform_mllt.mat "
        "transform/transform_lda.mat /tmp/final.mat\n";
    ParseOptions po(usage);
    bool b_is_affine = false, binary = true;
    std::string utt2spk_rspecifier;
    po.Register("b-is-affine", &b_is_affine,
                "Treat the last column of B as an offset (only relevant if A "
                "is affine)");
    po.Register("binary", &binary,
                "Write in binary mode (when the output is a single matrix)");
    po.Register("utt2spk", &utt2spk_rspecifier,
                "rspecifier for the utterance to speaker map, when A is per "
                "utterance and B per speaker");
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    const std::string a_in = po.GetArg(1), b_in = po.GetArg(2),
                      c_out = po.GetArg(3);
    const bool a_table = IsTableSpecifier(a_in), b_table = IsTableSpecifier(b_in);
    std::string ark, scp;
    const bool c_table =
        ClassifyWspecifier(c_out, &ark, &scp, nullptr) != WspecifierType::kNone;
    if ((a_table || b_table) != c_table)
      LK_ERR << "If A or B is a table the output must be a wspecifier, and "
                "otherwise a wxfilename (got " << a_in << ", " << b_in << ", "
             << c_out << ")";
    if (!utt2spk_rspecifier.empty() && !(a_table && b_table))
      LK_ERR << "--utt2spk needs both A and B to be tables";

    if (!c_table) {
      MatrixF a, b, c;
      ReadMatrixFile(a_in, &a);
      ReadMatrixFile(b_in, &b);
      if (!b_is_affine && a.cols() == a.rows() + 1 && a.rows() == b.rows() &&
          a.cols() == b.cols())
        LK_WARN << "It looks like you are composing two affine transforms "
                   "without --b-is-affine=true";
      ComposeTransforms(a, b, b_is_affine, &c);
      WriteKaldiObjectAtomic(c_out, binary, [&](std::ostream &os) {
        WriteKaldiMatrix(os, binary, c);
      });
      LK_LOG << "Wrote the " << c.rows() << " x " << c.cols()
             << " composed transform to " << PrintableWxfilename(c_out);
      return 0;
    }

    BaseFloatMatrixWriter writer(c_out);
    int64 num_done = 0, num_err = 0;
    auto compose_one = [&](const std::string &key, const MatrixF &a,
                           const MatrixF &b) {
      MatrixF c;
      try {
        ComposeTransforms(a, b, b_is_affine, &c);
      } catch (const Error &e) {
        LK_WARN << "Key " << key << ": " << e.message();
        ++num_err;
        return;
      }
      writer.Write(key, c);
      ++num_done;
    };
    bool ok = true;
    if (a_table) {
      SequentialBaseFloatMatrixReader a_reader(a_in);
      RandomAccessBaseFloatMatrixReader b_reader;
      RandomAccessTokenReader utt2spk;
      MatrixF b_global;
      if (b_table) {
        if (!b_reader.Open(b_in)) LK_ERR << "Cannot open " << b_in;
        if (!utt2spk_rspecifier.empty() && !utt2spk.Open(utt2spk_rspecifier))
          LK_ERR << "Cannot open " << utt2spk_rspecifier;
      } else {
        ReadMatrixFile(b_in, &b_global);
      }
      for (; !a_reader.Done(); a_reader.Next()) {
        const std::string &key = a_reader.Key();
        if (!b_table) {
          compose_one(key, a_reader.Value(), b_global);
          continue;
        }
        std::string b_key = key;
        if (utt2spk.IsOpen()) {
          if (!utt2spk.HasKey(key)) {
            LK_WARN << "No speaker for utterance " << key << " in "
                    << utt2spk_rspecifier;
            ++num_err;
            continue;
          }
          b_key = utt2spk.Value(key);
        }
        if (!b_reader.HasKey(b_key)) {
          LK_WARN << "No transform for " << b_key << " in " << b_in;
          ++num_err;
          continue;
        }
        compose_one(key, a_reader.Value(), b_reader.Value(b_key));
      }
      ok = a_reader.Close();
    } else {
      MatrixF a;
      ReadMatrixFile(a_in, &a);
      SequentialBaseFloatMatrixReader b_reader(b_in);
      for (; !b_reader.Done(); b_reader.Next())
        compose_one(b_reader.Key(), a, b_reader.Value());
      ok = b_reader.Close();
    }
    ok = writer.Close() && ok;
    LK_LOG << "Composed " << num_done << " transforms, " << num_err
           << " with errors.";
    return (ok && num_err == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
