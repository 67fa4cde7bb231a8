// gmmbin/gmm-info.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "gmm/am-diag-gmm.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Print the sizes of a GMM-HMM model file.\n"
        "\n"
        "Usage: gmm-info [options] <model-in>\n"
        "e.g.: gmm-info 1.mdl\n";
    ParseOptions po(usage);
    po.Read(argc, argv);
    if (po.NumArgs() != 1) {
      po.PrintUsage();
      return 1;
    }
    TransitionModel trans_model;
    AmDiagGmm am;
    ReadGmmModel(po.GetArg(1), &trans_model, &am);
    std::cout << "number of phones " << trans_model.GetPhones().size() << '\n'
              << "number of pdfs " << am.NumPdfs() << '\n'
              << "number of transition-ids " << trans_model.NumTransitionIds()
              << '\n'
              << "number of transition-states "
              << trans_model.NumTransitionStates() << '\n'
              << "feature dimension " << am.Dim() << '\n'
              << "number of gaussians " << am.NumGauss() << '\n';
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
