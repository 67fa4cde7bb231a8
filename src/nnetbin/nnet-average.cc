// nnetbin/nnet-average.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

#include "base/log.h"
#include "nnet/nnet-utils.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Average the parameters of models of the same structure, e.g. trained\n"
        "on different data splits (data-parallel training).\n"
        "\n"
        "Usage: nnet-average [options] <model1-in> <model2-in> ... <model-out>\n"
        "e.g.: nnet-average tiny.nnet tiny-init.nnet -\n";
    ParseOptions po(usage);
    bool binary = true;
    std::string weights_str;
    po.Register("binary", &binary, "Write the model in binary");
    po.Register("weights", &weights_str,
                "Comma-separated weight per model (default: equal)");
    po.Read(argc, argv);
    if (po.NumArgs() < 2) {
      po.PrintUsage();
      return 1;
    }
    const int32 num_in = po.NumArgs() - 1;
    std::vector<double> weights;
    if (!weights_str.empty()) {
      std::istringstream is(weights_str);
      std::string w;
      while (std::getline(is, w, ',')) {
        char *end = nullptr;
        double v = std::strtod(w.c_str(), &end);
        if (w.empty() || *end != '\0')
          LK_ERR << "Bad --weights '" << weights_str << "'";
        weights.push_back(v);
      }
    }
    std::vector<std::unique_ptr<Nnet<BaseFloat>>> models;
    std::vector<const Nnet<BaseFloat> *> ptrs;
    for (int32 i = 1; i <= num_in; i++) {
      models.emplace_back(new Nnet<BaseFloat>());
      models.back()->Read(po.GetArg(i));
      ptrs.push_back(models.back().get());
    }
    Nnet<BaseFloat> avg;
    AverageNnets(ptrs, weights, &avg);
    avg.Write(po.GetArg(num_in + 1), binary);
    LK_LOG << "Averaged " << num_in << " models into " << po.GetArg(num_in + 1);
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
