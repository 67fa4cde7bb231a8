// gmmbin/gmm-mixup.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cmath>
#include <iostream>
#include <random>

#include "base/log.h"
#include "gmm/am-diag-gmm.h"
#include "matrix/kaldi-matrix.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Change the number of Gaussians of a GMM-HMM: --mix-down merges,\n"
        "then --mix-up splits, with the Gaussians allocated to pdfs in\n"
        "proportion to occupancy^--power (occupancies from gmm-est\n"
        "--write-occs).\n"
        "\n"
        "Usage: gmm-mixup [options] <model-in> <occs-in> <model-out>\n"
        "e.g.: gmm-mixup --mix-up=300 --min-count=5 tri/1.mdl tri/1.occs /tmp/1.mix.mdl\n";
    ParseOptions po(usage);
    bool binary = true;
    int32 mixup = 0, mixdown = 0;
    float perturb_factor = 0.01f, power = 0.2f, min_count = 20.0f;
    po.Register("binary", &binary, "Write output in binary mode");
    po.Register("mix-up", &mixup,
                "Increase the number of Gaussians to this total (0: no "
                "mixing up)");
    po.Register("mix-down", &mixdown,
                "First merge Gaussians down to this total (0: no merging)");
    po.Register("perturb-factor", &perturb_factor,
                "While mixing up, perturb means by this times the standard "
                "deviation");
    po.Register("power", &power,
                "Exponent of the occupancy in allocating Gaussians to pdfs");
    po.Register("min-count", &min_count,
                "Minimum occupancy per Gaussian");
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    if (mixup < 0 || mixdown < 0 || !(power >= 0.0f) || !(min_count >= 0.0f) ||
        !(perturb_factor >= 0.0f))
      LK_ERR << "--mix-up, --mix-down, --power, --min-count and "
             << "--perturb-factor must be non-negative";
    TransitionModel trans_model;
    AmDiagGmm am;
    ReadGmmModel(po.GetArg(1), &trans_model, &am);
    VectorD occs;
    {
      const std::string rx = po.GetArg(2);
      bool b;
      Input in(rx, &b);
      try {
        ReadKaldiVector(in.Stream(), b, &occs);
      } catch (const Error &e) {
        LK_ERR << "Reading occupancies " << PrintableRxfilename(rx) << ": "
               << e.message();
      }
      if (occs.size() != am.NumPdfs())
        LK_ERR << "Occupancies " << PrintableRxfilename(rx) << " have "
               << occs.size() << " entries, the model " << po.GetArg(1)
               << " has " << am.NumPdfs() << " pdfs";
      for (Eigen::Index p = 0; p < occs.size(); ++p)
        if (!std::isfinite(occs[p]) || occs[p] < 0.0)
          LK_ERR << "Occupancies " << PrintableRxfilename(rx) << ": entry "
                 << p << " is " << occs[p] << ", expected a count >= 0";
    }
    const int32 before = am.NumGauss();
    if (mixdown > 0) {
      am.MergeByCount(occs, mixdown, power, min_count);
      LK_LOG << "Mixed down from " << before << " to " << am.NumGauss()
             << " Gaussians (target " << mixdown << ").";
    }
    if (mixup > 0) {
      std::mt19937 rng(1234);  // fixed, as in gmm-est: reproducible runs
      int32 n = am.NumGauss();
      am.SplitByCount(occs, mixup, perturb_factor, power, min_count, &rng);
      LK_LOG << "Mixed up from " << n << " to " << am.NumGauss()
             << " Gaussians (target " << mixup << ").";
      if (am.NumGauss() < mixup)
        LK_WARN << "Could not reach " << mixup << " Gaussians: --min-count="
                << min_count << " limits the pdfs with few frames";
    }
    WriteGmmModel(po.GetArg(3), binary, trans_model, am);
    LK_LOG << "Written model to " << po.GetArg(3) << ": " << am.NumPdfs()
           << " pdfs, " << before << " -> " << am.NumGauss() << " Gaussians.";
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
