// nnetbin/nnet-info.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "nnet/nnet-nnet.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Print the structure of a network: dims, parameter counts and\n"
        "statistics, frozen components.\n"
        "\n"
        "Usage: nnet-info [options] <model-rxfilename>\n"
        "e.g.: nnet-info tiny.nnet\n";
    ParseOptions po(usage);
    po.Read(argc, argv);
    if (po.NumArgs() != 1) {
      po.PrintUsage();
      return 1;
    }
    Nnet<BaseFloat> nnet;
    nnet.Read(po.GetArg(1));
    std::cout << nnet.Info();
    std::cout.flush();
    if (!std::cout) LK_ERR << "Writing to standard output failed";
    LK_LOG << "Printed info of " << nnet.NumComponents() << " components";
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
