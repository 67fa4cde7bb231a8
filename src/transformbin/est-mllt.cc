// transformbin/est-mllt.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "matrix/table-types.h"
#include "transform/mllt.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Estimate an MLLT (semi-tied covariance) transform from statistics of\n"
        "gmm-acc-mllt (summed over the files given), by Gales' row-by-row\n"
        "update starting from the identity.  Apply it to the features after\n"
        "the current transform (compose-transforms mllt.mat lda.mat) and to\n"
        "the model's means (gmm-transform-means).\n"
        "\n"
        "Usage: est-mllt [options] <mllt-mat-out> <mllt-acc-1> "
        "[<mllt-acc-2> ...]\n"
        "e.g.: est-mllt /tmp/mllt.mat transform/transform_mllt.acc\n";
    ParseOptions po(usage);
    bool binary = true;
    int32 num_iters = 200;
    po.Register("binary", &binary, "Write the matrix in binary mode");
    po.Register("num-iters", &num_iters,
                "Sweeps of the row-by-row update (Kaldi's is 200)");
    po.Read(argc, argv);
    if (po.NumArgs() < 2) {
      po.PrintUsage();
      return 1;
    }
    if (num_iters < 1) LK_ERR << "--num-iters must be >= 1, got " << num_iters;
    MlltAccs accs;
    for (int32 i = 2; i <= po.NumArgs(); ++i) {
      bool binary_in;
      Input in(po.GetArg(i), &binary_in);
      try {
        accs.Read(in.Stream(), binary_in, true);
      } catch (const Error &e) {
        LK_ERR << "Failed to read MLLT statistics from "
               << PrintableRxfilename(po.GetArg(i)) << ": " << e.message();
      }
    }
    MatrixD a = MatrixD::Identity(accs.Dim(), accs.Dim());
    double objf_impr = 0.0;
    MlltUpdate(accs.beta(), accs.G(), num_iters, &a, &objf_impr, nullptr);
    const MatrixF out = a.cast<float>();
    WriteKaldiObjectAtomic(po.GetArg(1), binary, [&](std::ostream &os) {
      WriteKaldiMatrix(os, binary, out);
    });
    LK_LOG << "Overall objective improvement " << objf_impr / accs.beta()
           << " per frame over " << accs.beta() << " frames; wrote the "
           << out.rows() << " x " << out.cols() << " MLLT matrix to "
           << PrintableWxfilename(po.GetArg(1));
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
