// feat/voice-activity-detection.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/voice-activity-detection.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/log.h"

namespace lipkit {

void VadEnergyOptions::Register(OptionsItf *opts) {
  opts->Register("vad-energy-threshold", &vad_energy_threshold,
                 "Constant term in the energy threshold for VAD (also see "
                 "--vad-energy-mean-scale)");
  opts->Register("vad-energy-mean-scale", &vad_energy_mean_scale,
                 "If this is set to s, to get the actual threshold we let m be "
                 "the mean log-energy of the file, and use s*m + "
                 "vad-energy-threshold");
  opts->Register("vad-frames-context", &vad_frames_context,
                 "Number of frames of context on each side of central frame, "
                 "in window for which energy is monitored");
  opts->Register("vad-proportion-threshold", &vad_proportion_threshold,
                 "Parameter controlling the proportion of frames within the "
                 "window that need to have more energy than the threshold");
}

void VadEnergyOptions::Validate() const {
  if (!std::isfinite(vad_energy_threshold) ||
      std::fabs(vad_energy_threshold) > 1e4f)
    LK_ERR << "--vad-energy-threshold must be finite, within +-1e4, got "
           << vad_energy_threshold;
  if (!(vad_energy_mean_scale >= 0.0f && vad_energy_mean_scale <= 100.0f))
    LK_ERR << "--vad-energy-mean-scale must be in [0, 100], got "
           << vad_energy_mean_scale;
  if (vad_frames_context < 0 || vad_frames_context > 10000)
    LK_ERR << "--vad-frames-context must be in [0, 10000], got "
           << vad_frames_context;
  if (!(vad_proportion_threshold > 0.0f && vad_proportion_threshold < 1.0f))
    LK_ERR << "--vad-proportion-threshold must be in (0, 1), got "
           << vad_proportion_threshold;
}

void ComputeVadEnergy(const VadEnergyOptions &opts, const MatrixF &feats,
                      VectorF *voiced) {
  opts.Validate();
  const Eigen::Index T = feats.rows();
  voiced->setZero(T);
  if (T == 0) return;
  if (feats.cols() == 0) LK_ERR << "features have no column 0 (log energy)";
  // Kaldi sums the float log energies in float (Vector::Sum).
  float sum = 0.0f;
  for (Eigen::Index t = 0; t < T; ++t) {
    const float e = feats(t, 0);
    if (!std::isfinite(e))
      LK_ERR << "log energy of frame " << t << " is " << e;
    sum += e;
  }
  float threshold = opts.vad_energy_threshold;
  if (opts.vad_energy_mean_scale != 0.0f)
    threshold += opts.vad_energy_mean_scale * sum / static_cast<float>(T);
  const int32 context = opts.vad_frames_context;
  for (Eigen::Index t = 0; t < T; ++t) {
    int32 num = 0, den = 0;
    for (Eigen::Index t2 = t - context; t2 <= t + context; ++t2) {
      if (t2 < 0 || t2 >= T) continue;
      ++den;
      if (feats(t2, 0) > threshold) ++num;
    }
    (*voiced)(t) = num >= den * opts.vad_proportion_threshold ? 1.0f : 0.0f;
  }
}

void VadPosteriorOptions::Register(OptionsItf *opts) {
  opts->Register("silence-threshold", &silence_threshold,
                 "A frame is unvoiced when its averaged posterior mass on "
                 "silence is at least this (in (0, 1))");
  opts->Register("window", &window,
                 "Frames (odd) over which the silence mass is averaged, "
                 "centred on each frame");
  opts->Register("dilate", &dilate,
                 "Widen each run of unvoiced (class) frames by this many "
                 "frames on both sides");
}

void VadPosteriorOptions::Validate() const {
  if (!(silence_threshold > 0.0f && silence_threshold < 1.0f))
    LK_ERR << "--silence-threshold must be in (0, 1), got "
           << silence_threshold;
  if (window < 1 || window % 2 == 0 || window > 1001)
    LK_ERR << "--window must be odd and in [1, 1001], got " << window;
  if (dilate < 0 || dilate > 1000)
    LK_ERR << "--dilate must be in [0, 1000], got " << dilate;
}

void ComputeVadPosteriors(const VadPosteriorOptions &opts,
                          const MatrixF &posteriors,
                          const std::vector<bool> &is_silence, VectorF *voiced,
                          VectorF *silence) {
  opts.Validate();
  const Eigen::Index T = posteriors.rows(), P = posteriors.cols();
  if (static_cast<size_t>(P) != is_silence.size())
    LK_ERR << "the posteriors have " << P << " columns (pdfs), the model "
           << is_silence.size();
  std::vector<double> mass(T, 0.0), prefix(T + 1, 0.0);
  for (Eigen::Index t = 0; t < T; t++) {
    for (Eigen::Index p = 0; p < P; p++) {
      const float v = posteriors(t, p);
      if (!std::isfinite(v) || v < 0.0f || v > 1.001f)
        LK_ERR << "frame " << t << ", pdf " << p << ": posterior " << v
               << " is not a probability (give the softmax output, not "
               << "log-posteriors)";
      if (is_silence[p]) mass[t] += v;
    }
    prefix[t + 1] = prefix[t] + mass[t];
  }
  voiced->resize(T);
  if (silence) silence->resize(T);
  const Eigen::Index h = opts.window / 2;
  for (Eigen::Index t = 0; t < T; t++) {
    const Eigen::Index a = std::max<Eigen::Index>(0, t - h),
                       b = std::min<Eigen::Index>(T, t + h + 1);
    const double avg = (prefix[b] - prefix[a]) / static_cast<double>(b - a);
    (*voiced)(t) = avg < opts.silence_threshold ? 1.0f : 0.0f;
    if (silence) (*silence)(t) = static_cast<float>(avg);
  }
  if (opts.dilate > 0) {
    const VectorF decided = *voiced;
    for (Eigen::Index t = 0; t < T; t++) {
      if (decided(t) != 0.0f) continue;
      const Eigen::Index a = std::max<Eigen::Index>(0, t - opts.dilate),
                         b = std::min<Eigen::Index>(T, t + opts.dilate + 1);
      for (Eigen::Index u = a; u < b; u++) (*voiced)(u) = 0.0f;
    }
  }
}

}  // namespace lipkit
