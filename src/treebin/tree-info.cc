// treebin/tree-info.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "tree/context-dep.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Print the number of pdfs, the context width and the central position\n"
        "of a decision tree.\n"
        "\n"
        "Usage: tree-info [options] <tree-in>\n"
        "e.g.: tree-info tree\n";
    ParseOptions po(usage);
    po.Read(argc, argv);
    if (po.NumArgs() != 1) {
      po.PrintUsage();
      return 1;
    }
    ContextDependency ctx;
    ReadContextDependency(po.GetArg(1), &ctx);
    std::cout << "num-pdfs " << ctx.NumPdfs() << '\n'
              << "context-width " << ctx.ContextWidth() << '\n'
              << "central-position " << ctx.CentralPosition() << '\n';
    std::cout.flush();
    if (!std::cout) LK_ERR << "Write error on standard output";
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
