// transformbin/est-lda.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>
#include <sstream>

#include "base/log.h"
#include "matrix/table-types.h"
#include "transform/lda-estimate.h"
#include "util/io-funcs.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Estimate an LDA transform from statistics of acc-lda (summed over\n"
        "the files given): the within-class covariance is made unit, then the\n"
        "top --dim eigenvectors of the between-class covariance are kept.\n"
        "The output is the matrix transform-feats applies (D' x D, or\n"
        "D' x (D + 1) with --remove-offset).\n"
        "\n"
        "Usage: est-lda [options] <lda-matrix-out> <lda-acc-1> "
        "[<lda-acc-2> ...]\n"
        "e.g.: est-lda --dim=20 /tmp/lda.mat transform/transform_lda.acc\n";
    ParseOptions po(usage);
    bool binary = true;
    std::string full_matrix_wxfilename;
    LdaEstimateOptions opts;
    po.Register("binary", &binary, "Write the matrix in binary mode");
    po.Register("write-full-matrix", &full_matrix_wxfilename,
                "Also write the full (D x D) LDA matrix to this location");
    opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() < 2) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    LdaAccs accs;
    for (int32 i = 2; i <= po.NumArgs(); ++i) {
      bool binary_in;
      Input in(po.GetArg(i), &binary_in);
      try {
        accs.Read(in.Stream(), binary_in, true);
      } catch (const Error &e) {
        LK_ERR << "Failed to read LDA statistics from "
               << PrintableRxfilename(po.GetArg(i)) << ": " << e.message();
      }
    }
    MatrixF lda, full;
    VectorD eig;
    accs.Estimate(opts, &lda, full_matrix_wxfilename.empty() ? nullptr : &full,
                  &eig);
    std::ostringstream eig_str;
    for (Eigen::Index i = 0; i < eig.size(); ++i)
      eig_str << (i ? " " : "") << eig(i);
    LK_LOG << "Data count is " << accs.TotalCount();
    LK_LOG << "LDA eigenvalues are [ " << eig_str.str() << " ]";
    LK_LOG << "Sum of all eigenvalues is " << eig.sum()
           << ", of the " << opts.dim << " retained "
           << eig.head(opts.dim).sum() << " ("
           << 100.0 * eig.head(opts.dim).sum() / eig.sum() << "%)";
    WriteKaldiObjectAtomic(po.GetArg(1), binary, [&](std::ostream &os) {
      WriteKaldiMatrix(os, binary, lda);
    });
    if (!full_matrix_wxfilename.empty())
      WriteKaldiObjectAtomic(full_matrix_wxfilename, binary,
                             [&](std::ostream &os) {
                               WriteKaldiMatrix(os, binary, full);
                             });
    LK_LOG << "Wrote the " << lda.rows() << " x " << lda.cols()
           << " LDA matrix to " << PrintableWxfilename(po.GetArg(1));
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
