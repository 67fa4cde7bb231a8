// transformbin/gmm-transform-means.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "gmm/am-diag-gmm.h"
#include "matrix/table-types.h"
#include "transform/transform-common.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Transform the means of every Gaussian of a GMM model with a linear\n"
        "(D x D: mu <- A mu) or affine (D x (D + 1): mu <- A mu + b)\n"
        "transform; variances and weights are kept.\n"
        "\n"
        "Usage: gmm-transform-means [options] <transform-matrix> <model-in> "
        "<model-out>\n"
        "e.g.: gmm-transform-means transform/transform_mllt.mat "
        "transform/transform_2.mdl /tmp/2_mllt.mdl\n";
    ParseOptions po(usage);
    bool binary = true;
    po.Register("binary", &binary, "Write the model in binary mode");
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    MatrixF transform;
    ReadMatrixFile(po.GetArg(1), &transform);
    TransitionModel trans_model;
    AmDiagGmm am;
    ReadGmmModel(po.GetArg(2), &trans_model, &am);
    try {
      TransformAmMeans(transform, &am);
    } catch (const Error &e) {
      LK_ERR << "Cannot apply " << PrintableRxfilename(po.GetArg(1)) << " to "
             << PrintableRxfilename(po.GetArg(2)) << ": " << e.message();
    }
    WriteGmmModel(po.GetArg(3), binary, trans_model, am);
    LK_LOG << "Transformed the means of " << am.NumGauss() << " Gaussians in "
           << am.NumPdfs() << " pdfs with a " << transform.rows() << " x "
           << transform.cols() << " transform; wrote "
           << PrintableWxfilename(po.GetArg(3));
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
