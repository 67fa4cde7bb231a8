// online/online-feature.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "online/online-feature.h"

#include <soxr.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "base/log.h"
#include "feat/resample.h"

namespace lipkit {

// ---------------------------------------------------------------------------
// OnlineResampler

OnlineResampler::OnlineResampler(double in_rate, double out_rate)
    : in_rate_(in_rate), out_rate_(out_rate) {
  if (!(in_rate > 0.0) || !(out_rate > 0.0) || !std::isfinite(in_rate) ||
      !std::isfinite(out_rate))
    LK_ERR << "Cannot resample from " << in_rate << " Hz to " << out_rate
           << " Hz";
  soxr_error_t error = nullptr;
  // The settings of ResamplingSource (compute-lmfb --resample=true).
  soxr_io_spec_t io = soxr_io_spec(SOXR_FLOAT32_I, SOXR_FLOAT32_I);
  soxr_quality_spec_t quality = soxr_quality_spec(SOXR_HQ, 0);
  soxr_runtime_spec_t runtime = soxr_runtime_spec(1);
  soxr_ = soxr_create(in_rate, out_rate, 1, &error, &io, &quality, &runtime);
  if (error != nullptr || soxr_ == nullptr)
    LK_ERR << "libsoxr cannot resample " << in_rate << " Hz to " << out_rate
           << " Hz: " << (error ? error : "unknown error");
}

OnlineResampler::~OnlineResampler() { soxr_delete(static_cast<soxr_t>(soxr_)); }

void OnlineResampler::Accept(const float *in, int64 n, std::vector<float> *out) {
  soxr_t s = static_cast<soxr_t>(soxr_);
  num_in_ += n;
  int64 pos = 0;
  while (pos < n) {
    // Room for everything this piece can give, plus the filter's slack.
    const size_t room =
        static_cast<size_t>((n - pos) * out_rate_ / in_rate_) + 64;
    const size_t old = out->size();
    out->resize(old + room);
    size_t idone = 0, odone = 0;
    soxr_error_t error = soxr_process(s, in + pos, static_cast<size_t>(n - pos),
                                      &idone, out->data() + old, room, &odone);
    if (error != nullptr) LK_ERR << "libsoxr error: " << error;
    out->resize(old + odone);
    num_out_ += static_cast<int64>(odone);
    pos += static_cast<int64>(idone);
    if (idone == 0 && odone == 0) break;  // should not happen; avoid a spin
  }
  LK_ASSERT(pos == n);
}

void OnlineResampler::Finish(std::vector<float> *out) {
  soxr_t s = static_cast<soxr_t>(soxr_);
  const int64 total = ResampledLength(num_in_, in_rate_, out_rate_);
  if (num_out_ > total)
    LK_ERR << "libsoxr gave " << num_out_ << " samples before the end, more "
           << "than the " << total << " of the whole signal";
  std::vector<float> buf(4096);
  while (num_out_ < total) {
    size_t odone = 0;
    soxr_error_t error = soxr_process(s, nullptr, 0, nullptr, buf.data(),
                                      buf.size(), &odone);
    if (error != nullptr) LK_ERR << "libsoxr error: " << error;
    if (odone == 0) break;
    const int64 take = std::min<int64>(odone, total - num_out_);
    out->insert(out->end(), buf.begin(), buf.begin() + take);
    num_out_ += take;
  }
  // As ResamplingSource does: pad to the promised length if it gave fewer.
  if (num_out_ < total) {
    out->insert(out->end(), total - num_out_, 0.0f);
    num_out_ = total;
  }
}

// ---------------------------------------------------------------------------
// OnlineFbank

OnlineFbank::OnlineFbank(const FbankOptions &opts)
    : opts_(opts),
      computer_(opts),
      geometry_(opts.frame_opts),
      window_(MakeWindowFunction(opts.frame_opts)),
      noise_(new DitherNoise(opts.frame_opts.seed)) {
  opts_.Validate();
}

void OnlineFbank::Reset() {
  noise_.reset(new DitherNoise(opts_.frame_opts.seed));
  resampler_.reset();
  input_rate_ = 0.0f;
  wave_.clear();
  wave_offset_ = num_samples_ = 0;
  input_finished_ = false;
  frames_.clear();
  frames_offset_ = num_ready_ = 0;
}

void OnlineFbank::AcceptWaveform(float sampling_rate, const float *samples,
                                 int64 n) {
  if (input_finished_)
    LK_ERR << "AcceptWaveform() after InputFinished() (call Reset() first)";
  if (!(sampling_rate > 0.0f) || !std::isfinite(sampling_rate))
    LK_ERR << "Bad sampling rate " << sampling_rate;
  if (input_rate_ == 0.0f) {
    input_rate_ = sampling_rate;
    if (sampling_rate != opts_.frame_opts.samp_freq)
      resampler_.reset(
          new OnlineResampler(sampling_rate, opts_.frame_opts.samp_freq));
  } else if (sampling_rate != input_rate_) {
    LK_ERR << "The sampling rate changed within an utterance, from "
           << input_rate_ << " to " << sampling_rate << " Hz";
  }
  for (int64 i = 0; i < n; ++i)
    if (!std::isfinite(samples[i]))
      LK_ERR << "Sample " << num_samples_ + i << " is not finite ("
             << samples[i] << ")";
  if (n == 0) return;
  if (resampler_) {
    resampled_.clear();
    resampler_->Accept(samples, n, &resampled_);
    AppendSamples(resampled_.data(), static_cast<int64>(resampled_.size()));
  } else {
    AppendSamples(samples, n);
  }
  ComputeReadyFrames();
}

void OnlineFbank::InputFinished() {
  if (input_finished_) return;
  if (resampler_) {
    resampled_.clear();
    resampler_->Finish(&resampled_);
    AppendSamples(resampled_.data(), static_cast<int64>(resampled_.size()));
  }
  input_finished_ = true;
  ComputeReadyFrames();
}

void OnlineFbank::AppendSamples(const float *x, int64 n) {
  // Drop what no later frame needs: samples before the next frame's start,
  // keeping the last two frame lengths for the reflection at the end.
  const int64 len = geometry_.FrameLength();
  const int64 next_start = std::max<int64>(0, geometry_.FrameStart(num_ready_));
  const int64 keep_from = std::max<int64>(
      0, std::min(next_start, num_samples_ - 2 * len));
  if (keep_from > wave_offset_ &&
      keep_from - wave_offset_ >= static_cast<int64>(wave_.size()) / 2) {
    wave_.erase(wave_.begin(), wave_.begin() + (keep_from - wave_offset_));
    wave_offset_ = keep_from;
  }
  wave_.insert(wave_.end(), x, x + n);
  num_samples_ += n;
}

void OnlineFbank::ComputeReadyFrames() {
  const int32 len = geometry_.FrameLength();
  const int32 padded = opts_.frame_opts.PaddedWindowSize();
  const int32 dim = Dim();
  const bool need_energy = computer_.NeedRawLogEnergy();
  float *frame = computer_.FrameBuffer();
  // Before the end, frame t is made only if it would exist in any longer
  // signal and its samples (with the reflection at the start) are here.
  const int64 num_frames = geometry_.NumFrames(num_samples_);
  for (int64 t = num_ready_; t < num_frames; ++t) {
    const int64 start = geometry_.FrameStart(t);
    if (!input_finished_ &&
        !(start + len <= num_samples_ && -start <= num_samples_))
      break;
    ExtractFrame(geometry_, t, wave_.data(), wave_offset_,
                 static_cast<int64>(wave_.size()), num_samples_, frame);
    if (padded > len) std::memset(frame + len, 0, (padded - len) * sizeof(float));
    float raw_log_energy = 0.0f;
    ProcessWindow(opts_.frame_opts, window_, noise_.get(), frame,
                  need_energy ? &raw_log_energy : nullptr);
    const size_t old = frames_.size();
    frames_.resize(old + dim);
    computer_.Compute(raw_log_energy, frames_.data() + old);
    ++num_ready_;
  }
}

void OnlineFbank::GetFrame(int64 t, float *row) const {
  if (t < frames_offset_ || t >= num_ready_)
    LK_ERR << "Frame " << t << " is not available (frames " << frames_offset_
           << " to " << num_ready_ - 1 << " are)";
  const int32 dim = Dim();
  std::copy(frames_.begin() + (t - frames_offset_) * dim,
            frames_.begin() + (t - frames_offset_ + 1) * dim, row);
}

void OnlineFbank::GetFrames(int64 first, int64 n, MatrixF *out) const {
  out->resize(std::max<int64>(0, n - first), Dim());
  for (int64 t = first; t < n; ++t) GetFrame(t, out->row(t - first).data());
}

void OnlineFbank::DiscardFramesBefore(int64 t) {
  t = std::min(t, num_ready_);
  if (t <= frames_offset_) return;
  const int32 dim = Dim();
  frames_.erase(frames_.begin(), frames_.begin() + (t - frames_offset_) * dim);
  frames_offset_ = t;
}

}  // namespace lipkit
