// bsc/bsc-rest-gate.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-rest-gate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/log.h"
#include "util/text-utils.h"

namespace lipkit {

void BscRestGateOptions::Register(OptionsItf *opts) {
  opts->Register("vad-min-silence", &min_silence,
                 "Seconds: with --vad-rspecifier, pauses shorter than this "
                 "count as speech (the mouth rests only in longer ones)");
  opts->Register("vad-ramp", &ramp,
                 "Seconds over which the mouth goes to rest after speech "
                 "(and leaves it before speech), a raised cosine");
  opts->Register("vad-frame-rate", &frame_rate,
                 "Frames per second of the BSCs and of the VAD decisions");
}

void BscClosureGateOptions::Register(OptionsItf *opts) {
  opts->Register("closure-ramp", &ramp,
                 "Seconds over which the lips close at each end of a run of "
                 "--closure-rspecifier's closure frames, a raised cosine");
}

void BscClosureGateOptions::Validate() const {
  if (!(ramp >= 0.0f && ramp <= 1.0f))
    LK_ERR << "--closure-ramp must be in [0, 1] s, got " << ramp;
  if (!(frame_rate > 0.0f && frame_rate <= 1000.0f))
    LK_ERR << "the frame rate must be in (0, 1000], got " << frame_rate;
}

void ComputeClosureGate(const BscClosureGateOptions &opts, const VectorF &open,
                        VectorF *gain) {
  opts.Validate();
  BscRestGateOptions rest;
  rest.min_silence = 0.0f;
  // A whole number of frames, so that a run's inner frames are exactly 0.
  rest.frame_rate = opts.frame_rate;
  rest.ramp = std::round(opts.ramp * opts.frame_rate) / opts.frame_rate;
  ComputeRestGate(rest, open, gain);
}

void BscRestGateOptions::Validate() const {
  if (!(min_silence >= 0.0f && min_silence <= 60.0f))
    LK_ERR << "--vad-min-silence must be in [0, 60] seconds, got "
           << min_silence;
  if (!(ramp >= 0.0f && ramp <= 10.0f))
    LK_ERR << "--vad-ramp must be in [0, 10] seconds, got " << ramp;
  if (!(frame_rate >= 1.0f && frame_rate <= 1000.0f))
    LK_ERR << "--vad-frame-rate must be in [1, 1000], got " << frame_rate;
}

std::vector<std::pair<Eigen::Index, Eigen::Index>> UnvoicedRuns(const VectorF &voiced) {
  std::vector<std::pair<Eigen::Index, Eigen::Index>> runs;
  const Eigen::Index T = voiced.size();
  for (Eigen::Index t = 0; t < T;) {
    if (voiced(t) > 0.5f) { ++t; continue; }
    Eigen::Index end = t;
    while (end < T && !(voiced(end) > 0.5f)) ++end;
    runs.emplace_back(t, end);
    t = end;
  }
  return runs;
}

void ComputeRestGate(const BscRestGateOptions &opts, const VectorF &voiced,
                     VectorF *gain) {
  opts.Validate();
  const Eigen::Index T = voiced.size();
  std::vector<bool> speech(T);
  for (Eigen::Index t = 0; t < T; ++t) {
    if (!std::isfinite(voiced(t)))
      LK_ERR << "voice activity of frame " << t << " is " << voiced(t);
    speech[t] = voiced(t) > 0.5f;
  }
  // Short pauses between speech count as speech.  A pause at either end of
  // the utterance is a real rest however short it is.
  const double min_frames = opts.min_silence * opts.frame_rate;
  for (const auto &run : UnvoicedRuns(voiced))
    if (run.first > 0 && run.second < T && static_cast<double>(run.second - run.first) < min_frames)
      std::fill(speech.begin() + run.first, speech.begin() + run.second, true);
  // Distance to the nearest speech frame, forwards then backwards.
  const Eigen::Index kFar = std::numeric_limits<int32>::max() / 2;
  std::vector<Eigen::Index> dist(T, kFar);
  Eigen::Index last = -kFar;
  for (Eigen::Index t = 0; t < T; ++t) {
    if (speech[t]) last = t;
    dist[t] = std::min(dist[t], t - last);
  }
  last = T + kFar;
  for (Eigen::Index t = T - 1; t >= 0; --t) {
    if (speech[t]) last = t;
    dist[t] = std::min(dist[t], last - t);
  }
  const double ramp_frames = opts.ramp * opts.frame_rate;
  gain->resize(T);
  for (Eigen::Index t = 0; t < T; ++t) {
    double g;
    if (dist[t] == 0) {
      g = 1.0;
    } else if (dist[t] >= kFar / 2 || static_cast<double>(dist[t]) >= ramp_frames) {
      g = 0.0;
    } else {
      g = 0.5 * (1.0 + std::cos(M_PI * static_cast<double>(dist[t]) / ramp_frames));
    }
    (*gain)(t) = static_cast<float>(g);
  }
}

void ApplyRestGate(const VectorF &gain, int32 tolerance, MatrixF *bsc) {
  const Eigen::Index T = bsc->rows();
  if (std::abs(static_cast<long>(gain.size() - T)) > tolerance)
    LK_ERR << "the voice activity has " << gain.size() << " frames, the BSCs "
           << T << " (tolerance " << tolerance << ")";
  if (T > 0 && gain.size() == 0) LK_ERR << "the voice activity is empty";
  for (Eigen::Index t = 0; t < T; ++t)
    bsc->row(t) *= gain(std::min<Eigen::Index>(t, gain.size() - 1));
}

VectorF ParseClosurePose(const std::string &spec, const BscNames &names) {
  VectorF pose = VectorF::Zero(names.Dim());
  std::vector<std::string> items;
  SplitStringToVector(spec, ",", true, &items);
  std::vector<bool> seen(names.Dim(), false);
  for (const std::string &item : items) {
    const size_t eq = item.find('=');
    float v = 0.0f;
    if (eq == std::string::npos || !ConvertStringToReal(item.substr(eq + 1), &v) ||
        !(v >= 0.0f && v <= 1.0f))
      LK_ERR << "--closure-pose: expected name=value with a value in [0, 1], "
             << "got '" << item << "'";
    const std::string name = item.substr(0, eq);
    const int32 j = names.Index(name);
    if (j < 0)
      LK_ERR << "--closure-pose: " << name << " is not in " << names.Source();
    if (seen[j]) LK_ERR << "--closure-pose: " << name << " is given twice";
    seen[j] = true;
    pose(j) = v;
  }
  return pose;
}

void ApplyClosureGate(const VectorF &gain, const VectorF &pose, int32 tolerance,
                      MatrixF *bsc) {
  const Eigen::Index T = bsc->rows();
  if (pose.size() != bsc->cols())
    LK_ERR << "the closure pose has " << pose.size() << " values, the BSCs "
           << bsc->cols() << " columns";
  if (std::abs(static_cast<long>(gain.size() - T)) > tolerance)
    LK_ERR << "the closure decisions have " << gain.size() << " frames, the "
           << "BSCs " << T << " (tolerance " << tolerance << ")";
  if (T > 0 && gain.size() == 0) LK_ERR << "the closure decisions are empty";
  for (Eigen::Index t = 0; t < T; ++t) {
    const float g = gain(std::min<Eigen::Index>(t, gain.size() - 1));
    bsc->row(t) = g * bsc->row(t) + (1.0f - g) * pose.transpose();
  }
}

void PostprocessBscGated(const BscPostprocessOptions &opts,
                         const VectorD &scales, const VectorF *rest_gain,
                         const VectorF *closure_gain, const VectorF &pose,
                         int32 tolerance, const MatrixF &in, MatrixF *out) {
  BscPostprocessOptions unclamped = opts;
  unclamped.clamp = false;
  PostprocessBsc(unclamped, scales, in, out);
  if (closure_gain) ApplyClosureGate(*closure_gain, pose, tolerance, out);
  if (rest_gain) ApplyRestGate(*rest_gain, tolerance, out);
  if (opts.clamp) *out = out->cwiseMax(opts.clamp_min).cwiseMin(opts.clamp_max);
}

}  // namespace lipkit
