// facebin/bsc-make-generic-model.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "face/generic-model.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Build the procedural generic face model (neutral mesh, mouth cavity, albedo,\n"
        "landmark vertices) with one blendshape per name in the names file, in that\n"
        "order.  Deterministic: the same options always give the same model.\n"
        "\n"
        "Usage: bsc-make-generic-model [options] <names-file> <model-out>\n"
        "e.g.: bsc-make-generic-model --binary=false arkit51_names.txt -\n";
    ParseOptions po(usage);
    bool binary = true;
    std::string obj_dir;
    GenericModelOptions opts;
    po.Register("binary", &binary, "Write the model in binary");
    po.Register("obj-dir", &obj_dir, "Also write the model as an OBJ rig into this directory");
    opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    std::vector<std::string> names;
    ReadNamesFile(po.GetArg(1), &names);
    BlendshapeModel model;
    MakeGenericModel(names, opts, &model);
    WriteBlendshapeModel(po.GetArg(2), binary, model);
    if (!obj_dir.empty()) WriteObjRig(obj_dir, model);
    LK_LOG << "Wrote a generic model with " << model.NumVertices() << " vertices, "
           << model.Triangles().size() << " triangles, " << model.NumShapes()
           << " blendshapes and " << model.NumLandmarks() << " landmarks ("
           << opts.ToString() << ")";
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
