// facebin/bsc-make-subject.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "face/generic-model.h"
#include "util/parse-options.h"
#include "util/text-utils.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Make a synthetic subject: the generic model with an identity of its own\n"
        "(smooth random offsets of the neutral face and of every blendshape),\n"
        "reproducible from the seed.  Used to render ground truth.\n"
        "\n"
        "Usage: bsc-make-subject [options] <generic-model-in> <seed> <model-out>\n"
        "e.g.: bsc-make-subject subject.mdl 3 -\n";
    ParseOptions po(usage);
    bool binary = true;
    SubjectOptions opts;
    po.Register("binary", &binary, "Write the model in binary");
    opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    uint32 seed;
    if (!ConvertStringToInteger(po.GetArg(2), &seed))
      LK_ERR << "seed must be a non-negative integer, got \"" << po.GetArg(2) << "\"";
    BlendshapeModel generic, subject;
    ReadBlendshapeModel(po.GetArg(1), &generic);
    MakeSyntheticSubject(generic, seed, opts, &subject);
    WriteBlendshapeModel(po.GetArg(3), binary, subject);
    double rms = std::sqrt((subject.Neutral() - generic.Neutral()).squaredNorm() /
                           generic.NumVertices());
    LK_LOG << "Subject " << seed << ": neutral differs from the generic by " << rms
           << " mm RMS (" << opts.ToString() << ")";
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
