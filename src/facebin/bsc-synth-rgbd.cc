// facebin/bsc-synth-rgbd.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "face/synth-data.h"
#include "matrix/table-types.h"
#include "util/kaldi-io.h"
#include "util/file-utils.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Render ground-truth trajectories of a face model into RGB-D utterance\n"
        "directories <out-dir>/<utt>/ (intrinsics.txt, frames.txt, color/, depth/,\n"
        "landmarks.ark) with the sensor noise model, and write <out-dir>/rgbd.list\n"
        "(\"<utt> <out-dir>/<utt>\" lines) for bsc-fit-rgbd.\n"
        "\n"
        "Usage: bsc-synth-rgbd [options] <model> <bsc-rspecifier> <pose-rspecifier> <out-dir>\n"
        "e.g.: bsc-synth-rgbd --width=160 --height=120 --fx=130 --fy=130 --write-color=false "
        "subject.mdl ark:bsc_true.ark ark:pose_true.ark synth-example\n";
    ParseOptions po(usage);
    SynthRgbdOptions opts;
    Camera cam;
    uint32 seed = 1;
    po.Register("seed", &seed, "Random seed of the sensor noise (utterance u adds u)");
    po.Register("width", &cam.width, "Image width, pixels");
    po.Register("height", &cam.height, "Image height, pixels");
    po.Register("fx", &cam.fx, "Focal length x, pixels");
    po.Register("fy", &cam.fy, "Focal length y, pixels");
    po.Register("cx", &cam.cx, "Principal point x, pixels (negative: image centre)");
    po.Register("cy", &cam.cy, "Principal point y, pixels (negative: image centre)");
    po.Register("depth-scale", &cam.depth_scale, "Millimetres per depth-PNG unit");
    cam.cx = cam.cy = -1;
    opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    if (cam.cx < 0) cam.cx = 0.5 * (cam.width - 1);
    if (cam.cy < 0) cam.cy = 0.5 * (cam.height - 1);
    cam.Check();
    BlendshapeModel model;
    ReadBlendshapeModel(po.GetArg(1), &model);
    SequentialBaseFloatMatrixReader bsc_reader(po.GetArg(2));
    RandomAccessBaseFloatMatrixReader pose_reader(po.GetArg(3));
    const std::string out = po.GetArg(4);
    MakeDirectories(out);
    std::string list;
    int32 num_done = 0, num_fail = 0, u = 0;
    for (; !bsc_reader.Done(); bsc_reader.Next()) {
      const std::string key = bsc_reader.Key();
      ++u;
      if (!pose_reader.HasKey(key)) {
        LK_WARN << "no pose for utterance " << key;
        ++num_fail;
        continue;
      }
      try {
        WriteSyntheticUtterance(model, bsc_reader.Value(), pose_reader.Value(key), cam, opts,
                                seed + u, out + "/" + key, key);
      } catch (const Error &e) {
        LK_WARN << "utterance " << key << ": " << e.message();
        ++num_fail;
        continue;
      }
      list += key + " " + out + "/" + key + "\n";
      ++num_done;
    }
    WriteFileAtomic(out + "/rgbd.list", list);
    LK_LOG << "Rendered " << num_done << " utterances, " << num_fail << " failed";
    return (num_done > 0 && num_fail == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
