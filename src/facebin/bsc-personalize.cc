// facebin/bsc-personalize.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "face/personalize.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Personalise a generic blendshape model to one subject from RGB-D sequences of\n"
        "known expressions (a neutral sequence plus expression sequences, the head\n"
        "rotating slightly): fit the neutral, then adapt the deltas of the shapes the\n"
        "examples use, each regularised towards the generic model.  The weights\n"
        "archive gives every frame's known BSCs (T x n) per utterance; the list is a\n"
        "text table \"<utt> <utterance-dir>\".  With --true-model, reports how far the\n"
        "generic and the personalised models are from it.\n"
        "\n"
        "Usage: bsc-personalize [options] <generic-model> <rgbd-list-rspecifier> "
        "<weights-rspecifier> <model-out>\n"
        "e.g.: bsc-personalize --iterations=1 --true-model=subject.mdl subject.mdl "
        "ark,t:rgbd.list ark:bsc_true.ark -\n";
    ParseOptions po(usage);
    PersonalizeOptions opts;
    TrackerOptions topts;
    bool binary = true;
    std::string true_model;
    po.Register("binary", &binary, "Write the model in binary");
    po.Register("true-model", &true_model, "The subject's true model, to report the error");
    opts.Register(&po);
    topts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    BlendshapeModel generic;
    ReadBlendshapeModel(po.GetArg(1), &generic);
    SequentialTokenReader list(po.GetArg(2));
    RandomAccessBaseFloatMatrixReader weights(po.GetArg(3));
    std::vector<ExpressionExample> ex;
    int32 num_fail = 0;
    for (; !list.Done(); list.Next()) {
      if (!weights.HasKey(list.Key())) {
        LK_WARN << "utterance " << list.Key() << ": no expression weights; skipped";
        ++num_fail;
        continue;
      }
      ex.push_back({list.Key(), list.Value(), weights.Value(list.Key())});
    }
    if (ex.empty()) LK_ERR << "no expression examples with weights";
    BlendshapeModel subject;
    PersonalizeModel(generic, ex, opts, topts, &subject);
    WriteBlendshapeModel(po.GetArg(4), binary, subject);
    if (!true_model.empty()) {
      BlendshapeModel truth;
      ReadBlendshapeModel(true_model, &truth);
      std::vector<int32> used;
      for (int32 k = 0; k < generic.NumShapes(); ++k) {
        bool u = false;
        for (const auto &e : ex) u = u || e.weights.col(k).squaredNorm() > 0;
        if (u) used.push_back(k);
      }
      for (bool align : {false, true}) {
        double gn, gd, pn, pd;
        ModelDistance(generic, truth, used, align, &gn, &gd);
        ModelDistance(subject, truth, used, align, &pn, &pd);
        LK_LOG << "Distance to the true model" << (align ? " after rigid alignment" : "")
               << ", RMS over vertices: neutral " << gn << " mm (generic) -> " << pn
               << " mm (personalised); deltas of the " << used.size() << " example shapes "
               << gd << " mm -> " << pd << " mm";
      }
    }
    LK_LOG << "Personalised from " << ex.size() << " sequences, " << num_fail << " skipped";
    return num_fail == 0 ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
