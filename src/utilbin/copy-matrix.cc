// utilbin/copy-matrix.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cmath>
#include <iostream>

#include "base/log.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"

namespace lipkit {
namespace {

struct CopyMatrixOptions {
  BaseFloat scale = 1.0;
  bool apply_log = false;
  bool apply_exp = false;
  BaseFloat apply_power = 1.0;
  void Register(OptionsItf *po) {
    po->Register("scale", &scale, "Multiply every element by this");
    po->Register("apply-log", &apply_log, "Take the natural log (after scale)");
    po->Register("apply-exp", &apply_exp, "Take exp() (after scale)");
    po->Register("apply-power", &apply_power,
                 "Raise every element to this power (after the above)");
  }
  void Validate() const {
    if (apply_log && apply_exp)
      LK_ERR << "--apply-log and --apply-exp cannot both be true";
  }
  void Apply(MatrixF *m) const {
    if (scale != 1.0) *m *= scale;
    if (apply_log) *m = m->array().log().matrix();
    if (apply_exp) *m = m->array().exp().matrix();
    if (apply_power != 1.0) *m = m->array().pow(apply_power).matrix();
  }
};

}  // namespace
}  // namespace lipkit

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Copy matrices (tables or single files), converting between binary\n"
        "and text and double and float, with optional element-wise maps.\n"
        "\n"
        "Usage: copy-matrix [options] <matrix-rspecifier> <matrix-wspecifier>\n"
        " or:   copy-matrix [options] <matrix-rxfilename> <matrix-wxfilename>\n"
        "e.g.: copy-matrix --binary=false float_matrix_single.bin -\n";
    ParseOptions po(usage);
    bool binary = true;
    CopyMatrixOptions opts;
    po.Register("binary", &binary, "Binary output, for single-file mode");
    opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    std::string in = po.GetArg(1), out = po.GetArg(2), dummy;
    if (ClassifyRspecifier(in, &dummy, nullptr) == RspecifierType::kNone) {
      MatrixF mat;
      ReadMatrixFile(in, &mat);
      opts.Apply(&mat);
      WriteMatrixFile(out, binary, mat);
      LK_LOG << "Copied " << mat.rows() << " x " << mat.cols() << " matrix.";
      return 0;
    }
    SequentialBaseFloatMatrixReader reader(in);
    BaseFloatMatrixWriter writer(out);
    int64 num_done = 0;
    for (; !reader.Done(); reader.Next(), ++num_done) {
      opts.Apply(&reader.Value());
      writer.Write(reader.Key(), reader.Value());
    }
    bool ok = reader.Close();
    ok = writer.Close() && ok;
    LK_LOG << "Copied " << num_done << " matrices.";
    return (ok && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
