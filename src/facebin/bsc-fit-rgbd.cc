// facebin/bsc-fit-rgbd.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "base/timer.h"
#include "face/rgbd-fit.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Track RGB-D utterances with a (personalised) blendshape model: per frame,\n"
        "rigid ICP with point-to-plane constraints, then the blendshape coefficients\n"
        "minimising w_d * point-to-plane + w_l * 2D landmarks + w_r * L1 in [0, 1]\n"
        "(Gauss-Seidel).  Frames without depth are fitted from their landmarks.\n"
        "The list is a text table \"<utt> <utterance-dir>\"; see the README for the\n"
        "directory layout.  Writes BSCs (T x n), head poses (T x 6: rotation vector\n"
        "in radians, translation in mm) and optionally per-frame residuals (T x 4:\n"
        "depth RMS mm, landmark RMS px, depth pairs, status 0 depth+landmarks,\n"
        "1 landmarks only, 2 depth only, 3 lost).\n"
        "\n"
        "Usage: bsc-fit-rgbd [options] <model> <rgbd-list-rspecifier> <bsc-wspecifier> "
        "<pose-wspecifier> [<residual-wspecifier>]\n"
        "e.g.: bsc-fit-rgbd subject.mdl ark,t:rgbd.list ark:bsc.ark ark,t:pose.txt\n";
    ParseOptions po(usage);
    TrackerOptions opts;
    float max_lost_frac = 0.5f;
    opts.Register(&po);
    po.Register("max-lost-frac", &max_lost_frac,
                "An utterance with a larger fraction of lost frames fails");
    po.Read(argc, argv);
    if (po.NumArgs() != 4 && po.NumArgs() != 5) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    BlendshapeModel model;
    ReadBlendshapeModel(po.GetArg(1), &model);
    SequentialTokenReader list(po.GetArg(2));
    BaseFloatMatrixWriter bsc_writer(po.GetArg(3)), pose_writer(po.GetArg(4));
    BaseFloatMatrixWriter resid_writer;
    if (!po.GetOptArg(5).empty() && !resid_writer.Open(po.GetOptArg(5)))
      LK_ERR << "could not open " << po.GetOptArg(5);
    int64 num_done = 0, num_fail = 0, frames = 0, lost = 0, bad_depth = 0;
    Timer timer;
    for (; !list.Done(); list.Next()) {
      const std::string key = list.Key(), dir = list.Value();
      MatrixF bsc, pose, resid;
      UtteranceFitStats st;
      try {
        FitRgbdUtterance(model, opts, dir, key, &bsc, &pose, &resid, &st);
      } catch (const Error &e) {
        LK_WARN << "utterance " << key << " (" << dir << "): " << e.message();
        ++num_fail;
        continue;
      }
      frames += st.frames;
      lost += st.lost;
      bad_depth += st.bad_depth;
      if (st.lost > max_lost_frac * st.frames) {
        LK_WARN << "utterance " << key << ": the face was lost in " << st.lost << " of "
                << st.frames << " frames (more than --max-lost-frac=" << max_lost_frac << ")";
        ++num_fail;
        continue;
      }
      bsc_writer.Write(key, bsc);
      pose_writer.Write(key, pose);
      if (!po.GetOptArg(5).empty()) resid_writer.Write(key, resid);
      ++num_done;
    }
    bool ok = list.Close();
    ok = bsc_writer.Close() && ok;
    ok = pose_writer.Close() && ok;
    if (!po.GetOptArg(5).empty()) ok = resid_writer.Close() && ok;
    double secs = timer.Elapsed();
    LK_LOG << "Fitted " << num_done << " utterances (" << frames << " frames, " << lost
           << " lost, " << bad_depth << " bad depth frames), " << num_fail << " failed; "
           << (secs > 0 ? frames / secs : 0.0) << " frames/s";
    return (ok && num_done > 0 && num_fail == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
