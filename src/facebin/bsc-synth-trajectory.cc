// facebin/bsc-synth-trajectory.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cstdio>
#include <iostream>

#include "base/log.h"
#include "face/blendshape-model.h"
#include "face/synth-data.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"
#include "util/text-utils.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Make random ground-truth trajectories for rendering: BSCs (T x n, smooth\n"
        "activations at random times, jawOpen often, blinks short) and head poses\n"
        "(T x 6: rotation vector in radians, translation in mm), for utterances\n"
        "named <prefix>0001, <prefix>0002, ...  Utterance u uses seed + u.\n"
        "With --fixed-expressions=a,b,... the BSCs are instead held fixed per\n"
        "utterance (personalisation examples): <prefix>0001 is neutral, the next\n"
        "ones have shape a, b, ... at weight 1; <num-utts> is then ignored.\n"
        "\n"
        "Usage: bsc-synth-trajectory [options] <model> <num-utts> <num-frames> "
        "<bsc-wspecifier> <pose-wspecifier>\n"
        "e.g.: bsc-synth-trajectory subject.mdl 2 30 ark:bsc.ark ark,t:-\n";
    ParseOptions po(usage);
    TrajectoryOptions opts;
    uint32 seed = 1;
    std::string prefix = "utt";
    po.Register("seed", &seed, "Random seed");
    po.Register("prefix", &prefix, "Utterance-id prefix");
    std::string fixed;
    po.Register("fixed-expressions", &fixed,
                "Comma-separated shape names: neutral plus one fixed expression each");
    opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 5) {
      po.PrintUsage();
      return 1;
    }
    int32 num_utts, num_frames;
    if (!ConvertStringToInteger(po.GetArg(2), &num_utts) || num_utts < 1)
      LK_ERR << "<num-utts> must be a positive integer, got \"" << po.GetArg(2) << "\"";
    if (!ConvertStringToInteger(po.GetArg(3), &num_frames) || num_frames < 1)
      LK_ERR << "<num-frames> must be a positive integer, got \"" << po.GetArg(3) << "\"";
    BlendshapeModel model;
    ReadBlendshapeModel(po.GetArg(1), &model);
    std::vector<std::string> fixed_names;
    if (!fixed.empty()) {
      SplitStringToVector(fixed, ",", true, &fixed_names);
      fixed_names.insert(fixed_names.begin(), "");
      num_utts = static_cast<int32>(fixed_names.size());
    }
    BaseFloatMatrixWriter bsc_writer(po.GetArg(4)), pose_writer(po.GetArg(5));
    for (int32 u = 1; u <= num_utts; ++u) {
      char key[64];
      std::snprintf(key, sizeof(key), "%s%04d", prefix.c_str(), u);
      MatrixF bsc, pose;
      SynthesizeTrajectory(model.Names(), num_frames, opts, seed + u, &bsc, &pose);
      if (!fixed_names.empty()) {
        bsc.setZero();
        const std::string &name = fixed_names[u - 1];
        if (!name.empty()) {
          int32 k = model.ShapeIndex(name);
          if (k < 0) LK_ERR << "--fixed-expressions: the model has no shape \"" << name << "\"";
          bsc.col(k).setOnes();
        }
      }
      bsc_writer.Write(key, bsc);
      pose_writer.Write(key, pose);
    }
    bool ok = bsc_writer.Close();
    ok = pose_writer.Close() && ok;
    LK_LOG << "Wrote " << num_utts << " trajectories of " << num_frames << " frames";
    return ok ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
