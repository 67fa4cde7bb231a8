// capi/lipkit-c.cc -- include/lipkit/lipkit.h over OnlineLipSync.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "lipkit/lipkit.h"

#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "base/log.h"
#include "online/online-lipsync.h"
#include "util/parse-options.h"
#include "util/text-utils.h"

struct lipkit_stream {
  std::unique_ptr<lipkit::LipSyncModel> model;
  std::unique_ptr<lipkit::OnlineLipSync> lipsync;
  int64_t next = 0;  // the next frame to pull
  std::vector<float> buf;
  lipkit::VectorF frame;
};

namespace {

thread_local std::string g_last_error;

void SetError(const std::string &what) { g_last_error = what; }

// Runs f, turning any exception into -1 and the thread's last error.
template <typename F>
int Guard(const char *fn, lipkit_stream *s, F f) {
  if (s == nullptr) {
    SetError(std::string(fn) + ": the stream is NULL");
    return -1;
  }
  try {
    return f();
  } catch (const lipkit::Error &e) {
    SetError(std::string(fn) + ": " + e.message());
  } catch (const std::exception &e) {
    SetError(std::string(fn) + ": " + e.what());
  } catch (...) {
    SetError(std::string(fn) + ": unknown error");
  }
  return -1;
}

}  // namespace

extern "C" {

lipkit_stream *lipkit_create(const char *regressor_dir, const char *options) {
  if (regressor_dir == nullptr) {
    SetError("lipkit_create: regressor_dir is NULL");
    return nullptr;
  }
  try {
    lipkit::OnlineLipSyncOptions opts;
    lipkit::ParseOptions po("lipkit_create options");
    opts.Register(&po);
    std::vector<std::string> args = {"lipkit", "--print-args=false"};
    std::vector<std::string> words;
    if (options != nullptr) lipkit::SplitStringToVector(options, " \t\n", true, &words);
    for (const std::string &w : words) {
      if (w == "--help" || w.compare(0, 2, "--") != 0)
        LK_ERR << "bad option '" << w << "' (expected --name=value)";
      args.push_back(w);
    }
    std::vector<const char *> argv;
    for (const std::string &a : args) argv.push_back(a.c_str());
    po.Read(static_cast<int>(argv.size()), argv.data());
    std::unique_ptr<lipkit_stream> s(new lipkit_stream);
    s->model.reset(new lipkit::LipSyncModel(regressor_dir, opts));
    s->lipsync.reset(new lipkit::OnlineLipSync(s->model.get()));
    g_last_error.clear();
    return s.release();
  } catch (const lipkit::Error &e) {
    SetError(std::string("lipkit_create: ") + e.message());
  } catch (const std::exception &e) {
    SetError(std::string("lipkit_create: ") + e.what());
  } catch (...) {
    SetError("lipkit_create: unknown error");
  }
  return nullptr;
}

void lipkit_destroy(lipkit_stream *s) { delete s; }

int lipkit_push_s16(lipkit_stream *s, int sample_rate, const int16_t *samples,
                    size_t n) {
  return Guard("lipkit_push_s16", s, [&] {
    if (samples == nullptr && n > 0) LK_ERR << "samples is NULL";
    s->buf.assign(samples, samples + n);
    s->lipsync->AcceptWaveform(static_cast<float>(sample_rate), s->buf.data(),
                               static_cast<lipkit::int64>(n));
    return 0;
  });
}

int lipkit_push_f32(lipkit_stream *s, int sample_rate, const float *samples,
                    size_t n) {
  return Guard("lipkit_push_f32", s, [&] {
    if (samples == nullptr && n > 0) LK_ERR << "samples is NULL";
    s->buf.resize(n);
    for (size_t i = 0; i < n; ++i) s->buf[i] = samples[i] * 32768.0f;
    s->lipsync->AcceptWaveform(static_cast<float>(sample_rate), s->buf.data(),
                               static_cast<lipkit::int64>(n));
    return 0;
  });
}

int lipkit_input_finished(lipkit_stream *s) {
  return Guard("lipkit_input_finished", s, [&] {
    s->lipsync->InputFinished();
    return 0;
  });
}

int lipkit_reset(lipkit_stream *s) {
  return Guard("lipkit_reset", s, [&] {
    s->lipsync->Reset();
    s->next = 0;
    return 0;
  });
}

int lipkit_frames_ready(const lipkit_stream *s) {
  return Guard("lipkit_frames_ready", const_cast<lipkit_stream *>(s), [&] {
    return static_cast<int>(s->lipsync->NumFramesReady() - s->next);
  });
}

int lipkit_pull_frame(lipkit_stream *s, float *values, int capacity,
                      double *time) {
  return Guard("lipkit_pull_frame", s, [&] {
    const int dim = s->lipsync->Dim();
    if (values == nullptr || capacity < dim)
      LK_ERR << "values needs room for " << dim << " floats, capacity is "
             << capacity;
    if (s->next >= s->lipsync->NumFramesReady()) return 0;
    s->lipsync->GetFrame(s->next, &s->frame);
    for (int j = 0; j < dim; ++j) values[j] = s->frame(j);
    if (time != nullptr) *time = s->next / s->lipsync->FrameRate();
    ++s->next;
    s->lipsync->DiscardFramesBefore(s->next);
    return 1;
  });
}

int lipkit_num_names(const lipkit_stream *s) {
  return Guard("lipkit_num_names", const_cast<lipkit_stream *>(s),
               [&] { return s->lipsync->Dim(); });
}

const char *lipkit_name(const lipkit_stream *s, int j) {
  if (s == nullptr || j < 0 || j >= s->lipsync->Dim()) {
    SetError("lipkit_name: no stream, or index out of range");
    return nullptr;
  }
  return s->lipsync->Names().Name(j).c_str();
}

double lipkit_frame_rate(const lipkit_stream *s) {
  if (s == nullptr) { SetError("lipkit_frame_rate: the stream is NULL"); return -1; }
  return s->lipsync->FrameRate();
}

double lipkit_look_ahead_ms(const lipkit_stream *s) {
  if (s == nullptr) { SetError("lipkit_look_ahead_ms: the stream is NULL"); return -1; }
  return s->lipsync->LookAheadMs();
}

const char *lipkit_last_error(void) { return g_last_error.c_str(); }

const char *lipkit_version(void) { return "0.1"; }

}  // extern "C"
