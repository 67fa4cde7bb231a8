// feat/feature-common.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/feature-common.h"

#include <algorithm>
#include <cstring>

#include "base/log.h"

namespace lipkit {

int64 VectorSampleSource::Read(float *buf, int64 max) {
  const int64 n = std::min(max, n_ - pos_);
  std::copy(data_ + pos_, data_ + pos_ + n, buf);
  pos_ += n;
  return n;
}

StreamingFeatureExtractor::StreamingFeatureExtractor(
    FrameFeatureComputer *computer, int64 block_size)
    : computer_(computer),
      opts_(computer->GetFrameOptions()),
      geometry_(opts_),
      window_(MakeWindowFunction(opts_)),
      block_size_(block_size),
      feature_(computer->Dim()) {
  LK_ASSERT(block_size_ > 0);
}

int64 StreamingFeatureExtractor::Run(
    SampleSource *source,
    const std::function<void(int64 num_frames)> &num_frames_known,
    const std::function<void(const float *row)> &row) {
  // buf_ holds samples [buf_off, buf_off + buf_.size()) of the signal.
  int64 buf_off = 0;
  buf_.clear();
  int64 num_samples = source->NumSamples();
  bool at_end = false;
  auto read_block = [&]() {
    const size_t old = buf_.size();
    buf_.resize(old + block_size_);
    const int64 got = source->Read(buf_.data() + old, block_size_);
    buf_.resize(old + got);
    if (got == 0) at_end = true;
  };
  if (num_samples < 0) {
    while (!at_end) read_block();
    num_samples = static_cast<int64>(buf_.size());
  }
  last_num_samples_ = num_samples;
  const int64 num_frames = geometry_.NumFrames(num_samples);
  if (num_frames_known) num_frames_known(num_frames);
  const int32 len = geometry_.FrameLength();
  const int32 padded = opts_.PaddedWindowSize();
  // Frames past the end reflect back to at least tail_min (one reflection
  // when the signal is longer than a frame; otherwise keep everything).
  int64 tail_min = 0;
  if (num_frames > 0 && num_samples >= 2 * static_cast<int64>(len)) {
    const int64 last_end = geometry_.FrameStart(num_frames - 1) + len;
    tail_min = std::max<int64>(0, 2 * num_samples - last_end);
  }
  DitherNoise noise(opts_.seed);
  const bool need_energy = computer_->NeedRawLogEnergy();
  float *frame = computer_->FrameBuffer();
  for (int64 t = 0; t < num_frames; t++) {
    const int64 start = geometry_.FrameStart(t);
    int64 need_end;
    if (start >= 0 && start + len <= num_samples)
      need_end = start + len;
    else if (start < 0 && start + len <= num_samples && -start <= num_samples)
      need_end = std::max<int64>(start + len, -start);
    else
      need_end = num_samples;
    while (buf_off + static_cast<int64>(buf_.size()) < need_end) {
      if (at_end)
        LK_ERR << "Audio ended after " << buf_off + buf_.size()
               << " samples; its header promised " << num_samples;
      // Drop samples no later frame needs before reading more.
      const int64 keep_from =
          std::max<int64>(0, std::min(start, tail_min));
      if (keep_from > buf_off &&
          keep_from - buf_off >= static_cast<int64>(buf_.size()) / 2) {
        const int64 drop = keep_from - buf_off;
        buf_.erase(buf_.begin(), buf_.begin() + drop);
        buf_off += drop;
      }
      read_block();
    }
    ExtractFrame(geometry_, t, buf_.data(), buf_off,
                 static_cast<int64>(buf_.size()), num_samples, frame);
    if (padded > len) std::memset(frame + len, 0, (padded - len) * sizeof(float));
    float raw_log_energy = 0.0f;
    ProcessWindow(opts_, window_, &noise, frame,
                  need_energy ? &raw_log_energy : nullptr);
    computer_->Compute(raw_log_energy, feature_.data());
    row(feature_.data());
  }
  return num_frames;
}

void StreamingFeatureExtractor::Compute(const float *wave, int64 n,
                                        MatrixF *features) {
  VectorSampleSource source(wave, n);
  int64 r = 0;
  const int32 dim = computer_->Dim();
  Run(
      &source, [&](int64 num_frames) { features->resize(num_frames, dim); },
      [&](const float *row) {
        std::copy(row, row + dim, features->row(r++).data());
      });
}

}  // namespace lipkit
