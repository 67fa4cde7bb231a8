// gmmbin/gmm-est.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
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
        "Maximum-likelihood re-estimation of a GMM-HMM from statistics:\n"
        "transition probabilities, then weights, means and variances (with\n"
        "variance flooring), then optionally mixing up by splitting.\n"
        "\n"
        "Usage: gmm-est [options] <model-in> <stats-in> <model-out>\n"
        "e.g.: gmm-est --mix-up=150 0.mdl 0.acc /tmp/1.mdl\n";
    ParseOptions po(usage);
    bool binary = true;
    int32 mixup = 0;
    float perturb_factor = 0.01f, power = 0.2f, min_count = 20.0f;
    std::string occs_wx;
    MleDiagGmmOptions gmm_opts;
    MleTransitionUpdateConfig tcfg;
    po.Register("binary", &binary, "Write output in binary mode");
    po.Register("mix-up", &mixup,
                "Increase the number of Gaussians to this total (0: no "
                "mixing up)");
    po.Register("perturb-factor", &perturb_factor,
                "While mixing up, perturb means by this times the standard "
                "deviation");
    po.Register("power", &power,
                "Exponent of the occupancy in allocating Gaussians to pdfs "
                "while mixing up");
    po.Register("min-count", &min_count,
                "Minimum occupancy per Gaussian after mixing up");
    po.Register("write-occs", &occs_wx,
                "File to write the per-pdf occupancies to (a float vector, "
                "as Kaldi's; the input of gmm-mixup)");
    gmm_opts.Register(&po);
    tcfg.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    gmm_opts.Validate();
    if (mixup < 0 || !(power >= 0.0f) || !(min_count >= 0.0f))
      LK_ERR << "--mix-up, --power and --min-count must be non-negative";
    TransitionModel trans_model;
    AmDiagGmm am;
    ReadGmmModel(po.GetArg(1), &trans_model, &am);
    VectorD trans_accs;
    AccumAmDiagGmm accs;
    {
      const std::string rx = po.GetArg(2);
      bool b;
      Input in(rx, &b);
      try {
        ReadKaldiVector(in.Stream(), b, &trans_accs);
        accs.Read(in.Stream(), b, false);
      } catch (const Error &e) {
        LK_ERR << "Reading statistics " << PrintableRxfilename(rx) << ": "
               << e.message();
      }
      if (accs.NumAccs() != am.NumPdfs())
        LK_ERR << "Statistics " << rx << " are for " << accs.NumAccs()
               << " pdfs, the model has " << am.NumPdfs();
      for (int32 p = 0; p < am.NumPdfs(); ++p)
        if (accs.GetAcc(p).NumGauss() != am.GetPdf(p).NumGauss() ||
            accs.GetAcc(p).Dim() != am.Dim())
          LK_ERR << "Statistics " << rx << " for pdf " << p << " have "
                 << accs.GetAcc(p).NumGauss() << " Gaussians of dimension "
                 << accs.GetAcc(p).Dim() << "; the model has "
                 << am.GetPdf(p).NumGauss() << " of dimension " << am.Dim();
    }
    double objf_impr, count;
    trans_model.MleUpdate(trans_accs, tcfg, &objf_impr, &count);
    LK_LOG << "Transition model update: Overall " << objf_impr / std::max(count, 1.0)
           << " log-like improvement per frame over " << count << " frames.";
    MleAmDiagGmmUpdate(gmm_opts, accs, &am, &objf_impr, &count);
    LK_LOG << "GMM update: Overall " << objf_impr / std::max(count, 1.0)
           << " objective function improvement per frame over " << count
           << " frames.";
    VectorD occs(am.NumPdfs());
    for (int32 p = 0; p < am.NumPdfs(); ++p)
      occs[p] = accs.GetAcc(p).TotalOccupancy();
    if (mixup > 0) {
      std::mt19937 rng(1234);  // fixed: training runs are reproducible
      int32 before = am.NumGauss();
      am.SplitByCount(occs, mixup, perturb_factor, power, min_count, &rng);
      LK_LOG << "Mixed up from " << before << " to " << am.NumGauss()
             << " Gaussians (target " << mixup << ").";
    }
    if (!occs_wx.empty())
      WriteKaldiObjectAtomic(occs_wx, binary, [&](std::ostream &os) {
        WriteKaldiVector(os, binary, VectorF(occs.cast<float>()));
      });
    WriteGmmModel(po.GetArg(3), binary, trans_model, am);
    LK_LOG << "Written model to " << po.GetArg(3) << ": " << am.NumPdfs()
           << " pdfs, " << am.NumGauss() << " Gaussians.";
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
