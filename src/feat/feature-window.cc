// feat/feature-window.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/feature-window.h"


#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "base/log.h"
#include "util/option-ranges.h"
#include "feat/kaldi-sums.h"

namespace lipkit {

void FrameExtractionOptions::Register(OptionsItf *opts) {
  opts->Register("sample-frequency", &samp_freq,
                 "Waveform data sample frequency (must match the waveform "
                 "file, unless --resample=true)");
  opts->Register("frame-length", &frame_length_ms, "Frame length in ms");
  opts->Register("frame-shift", &frame_shift_ms,
                 "Frame shift in ms (truncated to whole samples)");
  opts->Register("frame-rate", &frame_rate,
                 "If > 0, frames per second at an exact rate: frame t starts "
                 "at sample round(t * sample-frequency / frame-rate), so it "
                 "refers to time t / frame-rate, the time of video frame t "
                 "(with --snip-edges=false it is centred on (t + 1/2) / "
                 "frame-rate); overrides --frame-shift");
  opts->Register("preemphasis-coefficient", &preemph_coeff,
                 "Coefficient for use in signal preemphasis");
  opts->Register("remove-dc-offset", &remove_dc_offset,
                 "Subtract mean from waveform on each frame");
  opts->Register("dither", &dither,
                 "Dithering constant (0.0 means no dither). Use 0 for "
                 "reproducible output; see also --seed");
  opts->Register("seed", &seed, "Seed of the dither noise");
  opts->Register("window-type", &window_type,
                 "Type of window (\"hamming\"|\"hanning\"|\"povey\"|"
                 "\"rectangular\"|\"sine\"|\"blackman\")");
  opts->Register("blackman-coeff", &blackman_coeff,
                 "Constant coefficient for generalized Blackman window.");
  opts->Register("round-to-power-of-two", &round_to_power_of_two,
                 "If true, round window size to power of two by zero-padding "
                 "input to FFT.");
  opts->Register("snip-edges", &snip_edges,
                 "If true, end effects will be handled by outputting only "
                 "frames that completely fit in the file, and the number of "
                 "frames depends on the frame-length.  If false, the number "
                 "of frames depends only on the frame-shift, and we reflect "
                 "the data at the ends.");
  opts->Register("max-feature-vectors", &max_feature_vectors,
                 "Memory bound of Kaldi's online feature extraction; accepted "
                 "for compatibility, offline extraction streams anyway");
}

void FrameExtractionOptions::Validate() const {
  if (!(samp_freq > 0.0f))
    LK_ERR << "--sample-frequency must be positive, got " << samp_freq;
  // Stated ranges (finite: a float-to-int cast of inf or NaN is undefined),
  // checked before the sizes in samples are computed from them.
  CheckRealOption("sample-frequency", samp_freq, 1.0, 1.0e6);
  CheckRealOption("frame-length", frame_length_ms, 0.0, 10000.0);
  CheckRealOption("frame-shift", frame_shift_ms, 0.0, 10000.0);
  CheckRealOption("frame-rate", frame_rate, 0.0, 1.0e6);
  CheckRealOption("dither", dither, 0.0, 32768.0);
  CheckRealOption("preemphasis-coefficient", preemph_coeff, 0.0, 1.0);
  CheckRealOption("blackman-coeff", blackman_coeff, 0.0, 1.0);
  if (WindowSize() < 2)
    LK_ERR << "--frame-length=" << frame_length_ms << " ms gives "
           << WindowSize() << " samples at " << samp_freq
           << " Hz; need at least 2";
  if (frame_rate < 0.0f)
    LK_ERR << "--frame-rate must be >= 0, got " << frame_rate;
  if (frame_rate == 0.0f && WindowShift() < 1)
    LK_ERR << "--frame-shift=" << frame_shift_ms << " ms gives "
           << WindowShift() << " samples at " << samp_freq << " Hz";
  if (frame_rate > 0.0f && frame_rate > samp_freq)
    LK_ERR << "--frame-rate=" << frame_rate
           << " is above the sample frequency " << samp_freq;
  if (dither < 0.0f) LK_ERR << "--dither must be >= 0, got " << dither;
  if (preemph_coeff < 0.0f || preemph_coeff > 1.0f)
    LK_ERR << "--preemphasis-coefficient must be in [0, 1], got "
           << preemph_coeff;
  static const char *kTypes[] = {"povey", "hamming", "hanning",
                                 "rectangular", "sine", "blackman"};
  if (std::find_if(std::begin(kTypes), std::end(kTypes), [&](const char *s) {
        return window_type == s;
      }) == std::end(kTypes))
    LK_ERR << "Invalid --window-type=" << window_type
           << " (expected povey, hamming, hanning, rectangular, sine or "
              "blackman)";
}

std::string FrameExtractionOptions::ToString() const {
  std::ostringstream os;
  os << "--sample-frequency=" << samp_freq
     << " --frame-length=" << frame_length_ms
     << " --frame-shift=" << frame_shift_ms << " --frame-rate=" << frame_rate
     << " --dither=" << dither << " --seed=" << seed
     << " --preemphasis-coefficient=" << preemph_coeff
     << " --remove-dc-offset=" << (remove_dc_offset ? "true" : "false")
     << " --window-type=" << window_type
     << " --blackman-coeff=" << blackman_coeff
     << " --round-to-power-of-two="
     << (round_to_power_of_two ? "true" : "false")
     << " --snip-edges=" << (snip_edges ? "true" : "false");
  return os.str();
}

int32 RoundUpToNearestPowerOfTwo(int32 n) {
  LK_ASSERT(n > 0);
  int32 p = 1;
  while (p < n) p <<= 1;
  return p;
}

int32 FrameExtractionOptions::PaddedWindowSize() const {
  return round_to_power_of_two ? RoundUpToNearestPowerOfTwo(WindowSize())
                               : WindowSize();
}

std::vector<float> MakeWindowFunction(const FrameExtractionOptions &opts) {
  const int32 n = opts.WindowSize();
  LK_ASSERT(n > 1);
  std::vector<float> w(n);
  // Computed in double and stored in float, as Kaldi does.
  const double a = 2.0 * M_PI / (n - 1);
  const std::string &type = opts.window_type;
  for (int32 i = 0; i < n; i++) {
    const double x = i;
    double v;
    if (type == "hanning") {
      v = 0.5 - 0.5 * std::cos(a * x);
    } else if (type == "sine") {
      v = std::sin(0.5 * a * x);
    } else if (type == "hamming") {
      v = 0.54 - 0.46 * std::cos(a * x);
    } else if (type == "povey") {
      // Like hamming but goes to zero at the edges.
      v = std::pow(0.5 - 0.5 * std::cos(a * x), 0.85);
    } else if (type == "rectangular") {
      v = 1.0;
    } else if (type == "blackman") {
      v = opts.blackman_coeff - 0.5 * std::cos(a * x) +
          (0.5 - opts.blackman_coeff) * std::cos(2.0 * a * x);
    } else {
      LK_ERR << "Invalid window type " << type;
    }
    w[i] = static_cast<float>(v);
  }
  return w;
}

FrameGeometry::FrameGeometry(const FrameExtractionOptions &opts)
    : length_(opts.WindowSize()),
      shift_(opts.WindowShift()),
      exact_rate_(opts.frame_rate > 0.0f),
      fs_(opts.samp_freq),
      rate_(opts.frame_rate),
      snip_edges_(opts.snip_edges) {
  integral_rate_ = exact_rate_ && fs_ == std::floor(fs_) &&
                   rate_ == std::floor(rate_);
  fs_int_ = static_cast<int64>(fs_);
  rate_int_ = static_cast<int64>(rate_);
  if (!exact_rate_ && shift_ < 1)
    LK_ERR << "Frame shift of " << shift_ << " samples is not allowed";
}

int64 FrameGeometry::ShiftedSample(int64 t, bool half) const {
  // round((t + half/2) * fs / rate), halves rounded up; exact in integers
  // when both rates are whole numbers (the usual case: 16000 Hz, 60 fps).
  const int64 twice = 2 * t + (half ? 1 : 0);
  if (integral_rate_)
    return (twice * fs_int_ + rate_int_) / (2 * rate_int_);
  return static_cast<int64>(std::floor(twice * fs_ / (2.0 * rate_) + 0.5));
}

int64 FrameGeometry::FrameStart(int64 t) const {
  if (!exact_rate_) {
    if (snip_edges_) return t * shift_;
    const int64 mid = shift_ * t + shift_ / 2;
    return mid - length_ / 2;
  }
  if (snip_edges_) return ShiftedSample(t, false);
  return ShiftedSample(t, true) - length_ / 2;
}

int64 FrameGeometry::NumFrames(int64 num_samples) const {
  if (!exact_rate_) {
    if (snip_edges_)
      return num_samples < length_ ? 0 : 1 + (num_samples - length_) / shift_;
    return (num_samples + shift_ / 2) / shift_;
  }
  if (snip_edges_) {
    if (num_samples < length_) return 0;
    const int64 last_start = num_samples - length_;
    int64 t = static_cast<int64>(std::floor(last_start * rate_ / fs_)) + 2;
    while (t > 0 && FrameStart(t) > last_start) t--;
    return t + 1;
  }
  // As many frames as whole periods, halves rounded up: N * rate / fs.
  if (integral_rate_)
    return (2 * num_samples * rate_int_ + fs_int_) / (2 * fs_int_);
  return static_cast<int64>(std::floor(num_samples * rate_ / fs_ + 0.5));
}

void DitherNoise::Add(float dither, float *x, int32 n) {
  for (int32 i = 0; i < n; i++) x[i] += dither * normal_(gen_);
}

void ProcessWindow(const FrameExtractionOptions &opts,
                   const std::vector<float> &window_function,
                   DitherNoise *noise, float *frame, float *log_energy) {
  const int32 n = static_cast<int32>(window_function.size());
  if (opts.dither != 0.0f) {
    LK_ASSERT(noise != nullptr);
    noise->Add(opts.dither, frame, n);
  }
  if (opts.remove_dc_offset) {
    const float mean = KaldiSum(frame, n) / n;
    for (int32 i = 0; i < n; i++) frame[i] -= mean;
  }
  if (log_energy != nullptr) {
    *log_energy = std::log(std::max(KaldiDot(frame, frame, n),
                                    std::numeric_limits<float>::epsilon()));
  }
  if (opts.preemph_coeff != 0.0f) {
    const float c = opts.preemph_coeff;
    for (int32 i = n - 1; i > 0; i--) frame[i] -= c * frame[i - 1];
    frame[0] -= c * frame[0];
  }
  const float *w = window_function.data();
  for (int32 i = 0; i < n; i++) frame[i] *= w[i];
}

void ExtractFrame(const FrameGeometry &geometry, int64 t, const float *wave,
                  int64 wave_offset, int64 wave_size, int64 num_samples,
                  float *frame) {
  const int32 len = geometry.FrameLength();
  const int64 start = geometry.FrameStart(t);
  if (start >= 0 && start + len <= num_samples) {
    LK_ASSERT(start >= wave_offset && start + len <= wave_offset + wave_size);
    std::copy(wave + (start - wave_offset), wave + (start - wave_offset + len),
              frame);
    return;
  }
  LK_ASSERT(num_samples > 0);
  for (int32 j = 0; j < len; j++) {
    int64 s = start + j;
    // Reflect at the ends (repeatedly, for signals shorter than a frame).
    while (s < 0 || s >= num_samples) {
      if (s < 0)
        s = -s - 1;
      else
        s = 2 * num_samples - 1 - s;
    }
    LK_ASSERT(s >= wave_offset && s < wave_offset + wave_size);
    frame[j] = wave[s - wave_offset];
  }
}

}  // namespace lipkit
