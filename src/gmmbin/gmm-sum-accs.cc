// gmmbin/gmm-sum-accs.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "gmm/am-diag-gmm.h"
#include "matrix/kaldi-matrix.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Sum statistics files of GMM training (from gmm-acc-stats-ali).\n"
        "\n"
        "Usage: gmm-sum-accs [options] <stats-out> <stats-in1> <stats-in2> ...\n"
        "e.g.: gmm-sum-accs /tmp/0.acc 0.1.acc 0.2.acc\n";
    ParseOptions po(usage);
    bool binary = true;
    po.Register("binary", &binary, "Write output in binary mode");
    po.Read(argc, argv);
    if (po.NumArgs() < 2) {
      po.PrintUsage();
      return 1;
    }
    VectorD trans_accs;
    AccumAmDiagGmm accs;
    for (int i = 2; i <= po.NumArgs(); ++i) {
      const std::string rx = po.GetArg(i);
      bool b;
      Input in(rx, &b);
      try {
        VectorD t;
        ReadKaldiVector(in.Stream(), b, &t);
        if (i == 2) {
          trans_accs = t;
        } else if (t.size() != trans_accs.size()) {
          LK_ERR << "transition statistics have dimension " << t.size()
                 << ", the first file's " << trans_accs.size();
        } else {
          trans_accs += t;
        }
        accs.Read(in.Stream(), b, i > 2);
      } catch (const Error &e) {
        LK_ERR << "Reading statistics " << PrintableRxfilename(rx) << ": "
               << e.message();
      }
    }
    WriteKaldiObjectAtomic(po.GetArg(1), binary, [&](std::ostream &os) {
      WriteKaldiVector(os, binary, trans_accs);
      accs.Write(os, binary);
    });
    LK_LOG << "Summed " << po.NumArgs() - 1 << " statistics files; total count "
           << trans_accs.sum() << ", Gaussian occupancy "
           << accs.TotalOccupancy();
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
