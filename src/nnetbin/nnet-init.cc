// nnetbin/nnet-init.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <fstream>
#include <iostream>

#include "base/log.h"
#include "matrix/table-types.h"
#include "nnet/nnet-proto.h"
#include "nnet/nnet-utils.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Initialise a network from a prototype (one component per line, see\n"
        "src/nnet/nnet-proto.h); optionally set its <GlobalNormalize> from the\n"
        "mean and variance of a feature table.\n"
        "\n"
        "Usage: nnet-init [options] <proto-rxfilename> <model-wxfilename>\n"
        "e.g.: nnet-init --seed=1 --norm-feats=ark:feats.ark tiny.proto "
        "-\n";
    ParseOptions po(usage);
    uint32 seed = 777;
    bool binary = true;
    std::string norm_feats;
    po.Register("seed", &seed, "Seed of the parameter initialisation");
    po.Register("binary", &binary, "Write the model in binary");
    po.Register("norm-feats", &norm_feats,
                "Feature rspecifier whose global mean and variance set the "
                "first <GlobalNormalize> component");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    const std::string proto = po.GetArg(1), model_out = po.GetArg(2);
    Nnet<BaseFloat> nnet;
    {
      Input in(proto);
      InitNnetFromProto(in.Stream(), PrintableRxfilename(proto), seed, &nnet);
    }
    if (!norm_feats.empty()) {
      int32 c = 0;
      while (c < nnet.NumComponents() &&
             std::string(nnet.GetComponent(c).Type()) != "<GlobalNormalize>")
        c++;
      if (c == nnet.NumComponents())
        LK_ERR << "--norm-feats given but the prototype has no "
               << "<GlobalNormalize> component";
      auto &norm = static_cast<GlobalNormalize<BaseFloat> &>(nnet.GetComponent(c));
      VectorD sum, sum_sq;
      double count = 0;
      int32 num_done = 0, num_err = 0;
      SequentialBaseFloatMatrixReader reader(norm_feats);
      for (; !reader.Done(); reader.Next()) {
        const MatrixF &f = reader.Value();
        if (f.cols() != norm.InputDim() || !f.allFinite()) {
          LK_WARN << "Utterance " << reader.Key() << ": features "
                  << (f.allFinite() ? "have dim " + std::to_string(f.cols()) +
                                          ", expected " +
                                          std::to_string(norm.InputDim())
                                    : std::string("contain NaN or infinity"));
          num_err++;
          continue;
        }
        AccumulateFeatureStats(f, &sum, &sum_sq, &count);
        num_done++;
      }
      if (!reader.Close() || num_err > 0 || count == 0)
        LK_ERR << "Normalisation statistics: " << num_done << " utterances "
               << "used, " << num_err << " bad";
      norm.SetFromStats(sum, sum_sq, count);
      LK_LOG << "Normalisation from " << count << " frames of " << num_done
             << " utterances";
    }
    nnet.Write(model_out, binary);
    LK_LOG << "Initialised " << nnet.NumComponents() << " components, "
           << nnet.NumParams() << " parameters, seed " << seed << ", written to "
           << PrintableWxfilename(model_out);
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
