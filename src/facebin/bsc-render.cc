// facebin/bsc-render.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cstdio>
#include <algorithm>
#include <iostream>

#include "base/log.h"
#include "face/face-render.h"
#include "face/synth-data.h"
#include "matrix/table-types.h"
#include "util/file-utils.h"
#include "util/parse-options.h"
#include "util/text-utils.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Render BSC curves on a face model to shaded PNG frames:\n"
        "<out-dir>/<utt>/NNNNNN.png, a front view and a three-quarter view side by\n"
        "side (--views), and with --compare the same views for a second archive to\n"
        "the right (e.g. predicted | ground truth).  utils/make_video.sh renders\n"
        "one utterance and muxes it with its audio into an mp4.\n"
        "\n"
        "Usage: bsc-render [options] <model> <bsc-rspecifier> <out-dir>\n"
        "e.g.: bsc-render --width=160 --height=160 --every=4 --compare=ark:bsc_true.ark "
        "subject.mdl ark:bsc_true.ark render-example\n";
    ParseOptions po(usage);
    int32 width = 320, height = 320, every = 1;
    std::string views = "front,three-quarter", compare, poses;
    po.Register("width", &width, "Width of each view, pixels");
    po.Register("height", &height, "Height of each view, pixels");
    po.Register("every", &every, "Render every N-th frame");
    po.Register("views", &views, "Comma-separated views: front, three-quarter, profile");
    po.Register("compare", &compare, "Second BSC rspecifier, rendered to the right");
    po.Register("pose-rspecifier", &poses, "Head poses (T x 6) to apply; default a still head");
    int32 length_tolerance = 2;
    po.Register("length-tolerance", &length_tolerance,
                "Frame counts of the archives (and poses) may differ by this much; the "
                "shortest is rendered");
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    if (width < 16 || height < 16 || every < 1) LK_ERR << "bad --width, --height or --every";
    std::vector<double> yaws;
    {
      std::vector<std::string> v;
      SplitStringToVector(views, ",", true, &v);
      for (const std::string &s : v) {
        if (s == "front") yaws.push_back(0);
        else if (s == "three-quarter") yaws.push_back(35);
        else if (s == "profile") yaws.push_back(80);
        else LK_ERR << "--views: unknown view \"" << s << "\" (front, three-quarter, profile)";
      }
      if (yaws.empty()) LK_ERR << "--views is empty";
    }
    BlendshapeModel model;
    ReadBlendshapeModel(po.GetArg(1), &model);
    SequentialBaseFloatMatrixReader reader(po.GetArg(2));
    RandomAccessBaseFloatMatrixReader other, pose_reader;
    if (!compare.empty() && !other.Open(compare)) LK_ERR << "could not open --compare";
    if (!poses.empty() && !pose_reader.Open(poses)) LK_ERR << "could not open --pose-rspecifier";
    const std::string out = po.GetArg(3);
    int64 num_done = 0, num_fail = 0, frames = 0;
    for (; !reader.Done(); reader.Next()) {
      const std::string key = reader.Key();
      const MatrixF &bsc = reader.Value();
      std::vector<const MatrixF *> sets = {&bsc};
      if (!compare.empty()) {
        if (!other.HasKey(key)) {
          LK_WARN << "utterance " << key << ": not in --compare";
          ++num_fail;
          continue;
        }
        sets.push_back(&other.Value(key));
      }
      const MatrixF *pose = nullptr;
      if (!poses.empty()) {
        if (!pose_reader.HasKey(key)) {
          LK_WARN << "utterance " << key << ": no pose";
          ++num_fail;
          continue;
        }
        pose = &pose_reader.Value(key);
      }
      // Archives from different pipelines (features vs video frames) may
      // differ by a frame or two: the shortest is rendered.
      bool bad = false;
      Eigen::Index num_frames = bsc.rows(), longest = bsc.rows();
      for (const MatrixF *m : sets) {
        bad = bad || m->cols() != model.NumShapes();
        num_frames = std::min(num_frames, m->rows());
        longest = std::max(longest, m->rows());
      }
      if (pose) {
        bad = bad || pose->cols() != 6;
        num_frames = std::min(num_frames, pose->rows());
        longest = std::max(longest, pose->rows());
      }
      if (bad || longest - num_frames > length_tolerance) {
        LK_WARN << "utterance " << key << ": expected T x " << model.NumShapes()
                << " BSCs (and T x 6 poses) with T equal within --length-tolerance="
                << length_tolerance;
        ++num_fail;
        continue;
      }
      MakeDirectories(out + "/" + key);
      for (int32 t = 0; t < num_frames; t += every) {
        RigidTransform head;
        if (pose) {
          double p6[6] = {(*pose)(t, 0), (*pose)(t, 1), (*pose)(t, 2), 0, 0, 0};
          head = RigidTransform::FromVector(p6);
        }
        std::vector<RgbImage> parts;
        for (const MatrixF *m : sets)
          for (double yaw : yaws) {
            parts.emplace_back();
            RenderPortrait(model, m->row(t).transpose(), head, width, height, yaw, &parts.back());
          }
        RgbImage img;
        HConcat(parts, &img);
        char name[32];
        std::snprintf(name, sizeof(name), "/%06d.png", t);
        WritePngRgb(out + "/" + key + name, img);
        ++frames;
      }
      ++num_done;
    }
    LK_LOG << "Rendered " << frames << " frames of " << num_done << " utterances, " << num_fail
           << " failed";
    return (num_done > 0 && num_fail == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
