// utilbin/copy-feats.cc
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
        "Copy feature matrices (tables or single files), optionally writing\n"
        "them as Kaldi compressed matrices.\n"
        "\n"
        "Usage: copy-feats [options] <feature-rspecifier> <feature-wspecifier>\n"
        " or:   copy-feats [options] <feats-rxfilename> <feats-wxfilename>\n"
        "e.g.: copy-feats --compress=true ark:fbank40_hamming_10ms.ark ark,t:-\n";
    ParseOptions po(usage);
    bool binary = true, compress = false;
    int32 compression_method = 1;
    std::string num_frames_wspecifier;
    po.Register("binary", &binary,
                "Binary output, for single-file mode (tables use ark,t:)");
    po.Register("compress", &compress,
                "Write compressed matrices (CM, CM2 or CM3; see "
                "--compression-method)");
    po.Register("compression-method", &compression_method,
                "1: automatic (CM if more than 8 rows, else CM2), 2: CM, "
                "3: CM2 auto range, 4: CM2 integer, 5: CM3 auto range, "
                "6: CM3 integer 0..255, 7: CM3 range 0..1");
    po.Register("write-num-frames", &num_frames_wspecifier,
                "Wspecifier to write the number of frames of each utterance "
                "(e.g. ark,t:utt2num_frames)");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    if (compression_method < 1 || compression_method > 7)
      LK_ERR << "--compression-method must be 1..7, got " << compression_method;
    CompressionMethod method = static_cast<CompressionMethod>(compression_method);
    std::string in = po.GetArg(1), out = po.GetArg(2);
    std::string dummy;
    if (ClassifyRspecifier(in, &dummy, nullptr) == RspecifierType::kNone) {
      if (!num_frames_wspecifier.empty())
        LK_ERR << "--write-num-frames needs table (archive) input";
      MatrixF mat;
      ReadMatrixFile(in, &mat);
      if (compress) {
        CompressedMatrix cm;
        cm.CopyFromMat(mat, method);
        Output o(out, binary);
        cm.Write(o.Stream(), binary);
        if (!o.Close()) LK_ERR << "Failed to write " << PrintableWxfilename(out);
      } else {
        WriteMatrixFile(out, binary, mat);
      }
      LK_LOG << "Copied " << mat.rows() << " x " << mat.cols() << " matrix.";
      return 0;
    }
    SequentialBaseFloatMatrixReader reader(in);
    Int32Writer num_frames_writer;
    if (!num_frames_wspecifier.empty() &&
        !num_frames_writer.Open(num_frames_wspecifier))
      LK_ERR << "Cannot open " << num_frames_wspecifier;
    int64 num_done = 0;
    bool ok = true;
    if (compress) {
      CompressedMatrixWriter writer(out);
      CompressedMatrix cm;
      for (; !reader.Done(); reader.Next(), ++num_done) {
        cm.CopyFromMat(reader.Value(), method);
        writer.Write(reader.Key(), cm);
        if (num_frames_writer.IsOpen())
          num_frames_writer.Write(reader.Key(), reader.Value().rows());
      }
      ok = writer.Close();
    } else {
      BaseFloatMatrixWriter writer(out);
      for (; !reader.Done(); reader.Next(), ++num_done) {
        writer.Write(reader.Key(), reader.Value());
        if (num_frames_writer.IsOpen())
          num_frames_writer.Write(reader.Key(), reader.Value().rows());
      }
      ok = writer.Close();
    }
    ok = reader.Close() && ok;
    if (num_frames_writer.IsOpen()) ok = num_frames_writer.Close() && ok;
    LK_LOG << "Copied " << num_done << " feature matrices.";
    return (ok && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
