// face/synth-data.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/synth-data.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>

#include "base/log.h"
#include "matrix/table-types.h"
#include "util/file-utils.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

void TrajectoryOptions::Register(OptionsItf *o) {
  o->Register("frame-rate", &frame_rate, "Frames per second");
  o->Register("event-rate", &event_rate, "Activations per second of each blendshape");
  o->Register("jaw-rate", &jaw_rate, "Activations per second of jawOpen");
  o->Register("max-rotation", &max_rotation, "Head rotation amplitude, degrees");
  o->Register("max-translation", &max_translation, "Head translation amplitude, mm");
  o->Register("distance", &distance, "Head distance from the camera, mm");
}

void TrajectoryOptions::Validate() const {
  if (!(frame_rate > 0) || event_rate < 0 || jaw_rate < 0 || max_rotation < 0 ||
      max_rotation > 60 || max_translation < 0 || !(distance > 100))
    LK_ERR << "trajectory options out of range";
}

void SynthesizeTrajectory(const std::vector<std::string> &names, int32 num_frames,
                          const TrajectoryOptions &opts, uint32 seed, MatrixF *bsc,
                          MatrixF *pose) {
  opts.Validate();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  const int32 n = static_cast<int32>(names.size());
  const double dur = num_frames / opts.frame_rate;
  bsc->setZero(num_frames, n);
  for (int32 k = 0; k < n; ++k) {
    bool jaw = names[k] == "jawOpen";
    bool blink = names[k].rfind("eyeBlink", 0) == 0;
    double rate = jaw ? opts.jaw_rate : opts.event_rate;
    // Poisson arrivals; each activation is a raised-cosine bump.
    double t = -std::log(1.0 - unif(rng)) / std::max(rate, 1e-9);
    while (t < dur) {
      double len = blink ? 0.15 + 0.1 * unif(rng) : jaw ? 0.15 + 0.3 * unif(rng)
                                                         : 0.4 + 0.8 * unif(rng);
      double amp = blink ? 0.8 + 0.2 * unif(rng) : 0.2 + 0.7 * unif(rng);
      int32 f0 = static_cast<int32>(std::floor((t - 0.5 * len) * opts.frame_rate));
      int32 f1 = static_cast<int32>(std::ceil((t + 0.5 * len) * opts.frame_rate));
      for (int32 f = std::max(0, f0); f <= std::min(num_frames - 1, f1); ++f) {
        double ph = (f / opts.frame_rate - t) / len;
        if (std::fabs(ph) < 0.5)
          (*bsc)(f, k) += static_cast<float>(amp * 0.5 * (1 + std::cos(2 * M_PI * ph)));
      }
      t += -std::log(1.0 - unif(rng)) / std::max(rate, 1e-9);
    }
  }
  for (int32 f = 0; f < num_frames; ++f)
    for (int32 k = 0; k < n; ++k) (*bsc)(f, k) = std::min((*bsc)(f, k), 1.0f);
  pose->resize(num_frames, 6);
  double amp[6], freq[6], phase[6];
  const double rot = opts.max_rotation * M_PI / 180.0;
  const double scale[6] = {0.6 * rot, rot, 0.4 * rot, opts.max_translation,
                           opts.max_translation, opts.max_translation};
  for (int d = 0; d < 6; ++d) {
    amp[d] = scale[d] * (0.5 + 0.5 * unif(rng));
    freq[d] = 0.1 + 0.3 * unif(rng);
    phase[d] = 2 * M_PI * unif(rng);
  }
  for (int32 f = 0; f < num_frames; ++f) {
    double t = f / opts.frame_rate;
    for (int d = 0; d < 6; ++d)
      (*pose)(f, d) = static_cast<float>(amp[d] * std::sin(2 * M_PI * freq[d] * t + phase[d]));
    (*pose)(f, 5) -= opts.distance;
  }
}

std::string RgbdUtterance::ColorPath(int32 t) const {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "/color/%06d.png", t);
  return dir + buf;
}

std::string RgbdUtterance::DepthPath(int32 t) const {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "/depth/%06d.png", t);
  return dir + buf;
}

void ReadRgbdUtterance(const std::string &dir, const std::string &key, RgbdUtterance *utt) {
  utt->dir = dir;
  utt->key = key;
  ReadCameraFile(dir + "/intrinsics.txt", &utt->cam);
  std::istringstream is(ReadWholeFile(dir + "/frames.txt"));
  utt->times.clear();
  utt->has_depth.clear();
  std::string line;
  int32 lineno = 0;
  while (std::getline(is, line)) {
    ++lineno;
    std::vector<std::string> f;
    SplitStringToVector(line, " \t\r", true, &f);
    if (f.empty()) continue;
    int32 idx, hd;
    double t;
    if (f.size() != 3 || !ConvertStringToInteger(f[0], &idx) || !ConvertStringToReal(f[1], &t) ||
        !ConvertStringToInteger(f[2], &hd) || (hd != 0 && hd != 1))
      LK_ERR << dir << "/frames.txt line " << lineno
             << ": expected \"<index> <time-s> <has-depth 0|1>\", got \"" << line << "\"";
    if (idx != utt->NumFrames())
      LK_ERR << dir << "/frames.txt line " << lineno << ": frame index " << idx
             << ", expected " << utt->NumFrames() << " (indices count up from 0)";
    utt->times.push_back(t);
    utt->has_depth.push_back(hd == 1);
  }
  if (utt->times.empty()) LK_ERR << dir << "/frames.txt has no frames";
  SequentialBaseFloatMatrixReader reader("ark:" + dir + "/landmarks.ark");
  bool found = false;
  for (; !reader.Done(); reader.Next())
    if (reader.Key() == key) {
      utt->landmarks = reader.Value();
      found = true;
      break;
    }
  if (!found) LK_ERR << dir << "/landmarks.ark has no entry for utterance " << key;
  if (utt->landmarks.rows() != utt->NumFrames())
    LK_ERR << dir << "/landmarks.ark: " << utt->landmarks.rows() << " rows for "
           << utt->NumFrames() << " frames in frames.txt";
}

void SynthRgbdOptions::Register(OptionsItf *o) {
  o->Register("depth-every", &depth_every,
              "A depth frame every N colour frames (2: 30 fps depth beside 60 fps colour)");
  o->Register("write-color", &write_color, "Write the colour frames");
  o->Register("frame-rate", &frame_rate, "Colour frames per second (for frames.txt)");
  noise.Register(o);
}

void SynthRgbdOptions::Validate() const {
  if (depth_every < 1) LK_ERR << "--depth-every must be >= 1";
  noise.Validate();
}

void WriteSyntheticUtterance(const BlendshapeModel &model, const MatrixF &bsc,
                             const MatrixF &pose, const Camera &cam,
                             const SynthRgbdOptions &opts, uint32 seed,
                             const std::string &dir, const std::string &key) {
  opts.Validate();
  const int32 nf = static_cast<int32>(bsc.rows());
  if (bsc.cols() != model.NumShapes() || pose.rows() != nf || pose.cols() != 6)
    LK_ERR << "utterance " << key << ": BSCs are " << bsc.rows() << " x " << bsc.cols()
           << " and poses " << pose.rows() << " x " << pose.cols() << "; expected T x "
           << model.NumShapes() << " and T x 6";
  MakeDirectories(dir + "/depth");
  if (opts.write_color) MakeDirectories(dir + "/color");
  WriteCameraFile(dir + "/intrinsics.txt", cam);
  std::mt19937 rng(seed);
  FaceRenderer renderer(cam);
  RgbdUtterance names;
  names.dir = dir;
  MatrixF lms(nf, 2 * model.NumLandmarks()), verts;
  std::ostringstream frames;
  frames.precision(9);
  DepthImage depth;
  RgbImage color;
  for (int32 t = 0; t < nf; ++t) {
    VectorF x = bsc.row(t).transpose();
    double p6[6];
    for (int d = 0; d < 6; ++d) p6[d] = pose(t, d);
    PosedMesh(model, x, RigidTransform::FromVector(p6), &verts);
    bool has_depth = t % opts.depth_every == 0;
    renderer.Render(verts, model.Triangles(), model.Colors(),
                    opts.write_color ? &color : nullptr);
    if (opts.write_color) WritePngRgb(names.ColorPath(t), color);
    if (has_depth) {
      renderer.NoisyDepth(opts.noise, &rng, &depth);
      WritePng16(names.DepthPath(t), depth);
    }
    VectorF uv;
    ProjectLandmarks(verts, model.Landmarks(), cam, opts.noise.landmark_noise, &rng, &uv);
    lms.row(t) = uv.transpose();
    frames << t << ' ' << t / opts.frame_rate << ' ' << (has_depth ? 1 : 0) << '\n';
  }
  WriteFileAtomic(dir + "/frames.txt", frames.str());
  BaseFloatMatrixWriter writer("ark:" + dir + "/landmarks.ark");
  writer.Write(key, lms);
  if (!writer.Close()) LK_ERR << "could not write " << dir << "/landmarks.ark";
}

}  // namespace lipkit
