// facebin/bsc-copy-model.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "face/blendshape-model.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Copy a blendshape model, converting between the binary and text model\n"
        "files and OBJ rig directories (neutral.obj, shapes/<name>.obj,\n"
        "bsc_names.txt, landmarks.txt).  An input that is a directory is read as\n"
        "an OBJ rig; with --obj=true the output is written as one.\n"
        "\n"
        "Usage: bsc-copy-model [options] <model-in> <model-out>\n"
        "e.g.: bsc-copy-model --binary=false subject.mdl -\n";
    ParseOptions po(usage);
    bool binary = true, obj = false;
    po.Register("binary", &binary, "Write the model file in binary");
    po.Register("obj", &obj, "Write <model-out> as an OBJ rig directory");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    BlendshapeModel model;
    ReadBlendshapeModel(po.GetArg(1), &model);
    if (obj)
      WriteObjRig(po.GetArg(2), model);
    else
      WriteBlendshapeModel(po.GetArg(2), binary, model);
    LK_LOG << "Copied a model with " << model.NumVertices() << " vertices and "
           << model.NumShapes() << " blendshapes";
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
