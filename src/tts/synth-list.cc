// tts/synth-list.cc
#include "tts/synth-list.h"

#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>

#include <ostream>
#include <sstream>

#include "base/log.h"
#include "feat/resample.h"
#include "feat/wave-reader.h"
#include "matrix/matrix-common.h"
#include "util/kaldi-io.h"
#include "util/options-itf.h"
#include "util/text-utils.h"

namespace lipkit {

bool ParseSynthLine(const std::string &line, bool voice_per_line, SynthLine *out) {
  std::istringstream is(line);
  SynthLine l;
  if (!(is >> l.utt) || (voice_per_line && !(is >> l.voice))) return false;
  if (!(is >> l.rate >> l.pitch) || !std::getline(is >> std::ws, l.text)) return false;
  Trim(&l.text);
  if (l.text.empty()) return false;
  *out = l;
  return true;
}

int32 SynthLineInt(const std::string &value, const char *what) {
  int32 v = 0;
  if (!ConvertStringToInteger(value, &v)) LK_ERR << "the " << what << " '" << value << "' is not an integer";
  return v;
}

float SynthLineFloat(const std::string &value, const char *what) {
  float v = 0;
  if (!ConvertStringToReal(value, &v)) LK_ERR << "the " << what << " '" << value << "' is not a number";
  return v;
}

void WriteSynthWaves(const std::string &utt, const std::vector<int16> &samples,
                     int32 synth_rate, const std::vector<WaveOutput> &outputs) {
  std::vector<float> x(samples.begin(), samples.end());
  for (const WaveOutput &o : outputs) {
    std::vector<float> y;
    const std::vector<float> *src = &x;
    if (o.sample_rate != synth_rate) {
      y = Resample(x.data(), x.size(), synth_rate, o.sample_rate);
      src = &y;
    }
    MatrixF wave(1, src->size());
    for (size_t i = 0; i < src->size(); ++i) wave(0, i) = (*src)[i];
    std::ostringstream os;
    WriteWave16(os, o.sample_rate, wave);
    WriteFileAtomic(o.dir + "/" + utt + ".wav", os.str());
  }
}

namespace {

struct NumberedLine {
  int64 n;
  SynthLine line;
};

// Speaks lines [begin, end) and adds to *stats.
void SpeakLines(const std::string &list_rxfilename, const std::vector<NumberedLine> &lines,
                size_t begin, size_t end, const SynthFunction &synth,
                const std::vector<WaveOutput> &outputs, std::ostream *timings,
                SynthListStats *stats) {
  std::vector<int16> samples;
  std::vector<PhonemeEvent> events;
  for (size_t i = begin; i < end; ++i) {
    const SynthLine &line = lines[i].line;
    int32 rate = 0;
    try {
      rate = synth(line, &samples, &events);
      WriteSynthWaves(line.utt, samples, rate, outputs);
    } catch (const std::exception &e) {
      LK_WARN << list_rxfilename << " line " << lines[i].n << ": utterance " << line.utt << ": "
              << e.what();
      ++stats->num_fail;
      continue;
    }
    *timings << line.utt << ' ' << samples.size() << ' ' << rate;
    for (const PhonemeEvent &e : events) *timings << ' ' << e.phoneme << ' ' << e.start_sample;
    *timings << '\n';
    stats->seconds += static_cast<double>(samples.size()) / rate;
    ++stats->num_done;
  }
}

// Speaks lines [begin, end) in a child process (fork): the child starts
// from the synthesizer as this process holds it, and whatever state the
// lines leave in it dies with the child.
void SpeakLinesInChild(const std::string &list_rxfilename, const std::vector<NumberedLine> &lines,
                       size_t begin, size_t end, const SynthFunction &synth,
                       const std::vector<WaveOutput> &outputs, std::ostream *timings,
                       SynthListStats *stats) {
  int fds[2];
  if (pipe(fds) != 0) LK_ERR << "pipe failed: " << std::strerror(errno);
  timings->flush();
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = fork();
  if (pid < 0) LK_ERR << "fork failed: " << std::strerror(errno);
  if (pid == 0) {
    close(fds[0]);
    SynthListStats st;
    int status = 0;
    try {
      SpeakLines(list_rxfilename, lines, begin, end, synth, outputs, timings, &st);
      timings->flush();
      std::ostringstream os;
      os.precision(17);
      os << st.num_done << ' ' << st.num_fail << ' ' << st.seconds << '\n';
      const std::string msg = os.str();
      if (write(fds[1], msg.data(), msg.size()) != static_cast<ssize_t>(msg.size())) status = 1;
    } catch (const std::exception &e) {
      std::cerr << e.what() << '\n';
      status = 1;
    }
    std::cerr.flush();
    // No destructors, no atexit handlers: the engine belongs to the parent.
    _exit(status);
  }
  close(fds[1]);
  std::string msg;
  char buf[256];
  for (ssize_t k; (k = read(fds[0], buf, sizeof(buf))) != 0;) {
    if (k < 0) {
      if (errno == EINTR) continue;
      break;
    }
    msg.append(buf, k);
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  SynthListStats st;
  std::istringstream is(msg);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !(is >> st.num_done >> st.num_fail >> st.seconds)) {
    LK_WARN << list_rxfilename << " lines " << lines[begin].n << ".." << lines[end - 1].n
            << ": the process speaking them failed";
    st = SynthListStats();
    st.num_fail = static_cast<int32>(end - begin);
  }
  stats->num_done += st.num_done;
  stats->num_fail += st.num_fail;
  stats->seconds += st.seconds;
}

}  // namespace

SynthListStats SynthesizeList(const std::string &list_rxfilename, bool voice_per_line,
                              const SynthFunction &synth, const std::vector<WaveOutput> &outputs,
                              std::ostream *timings, bool fresh_per_voice) {
  // Every utterance allocates and frees audio buffers of some hundred KB
  // (the engine's stream, the resampled copies, the WAV bytes). glibc would
  // map and unmap each one, and the page faults of touching them again took
  // a quarter of espeak-synth's time; keeping freed memory in the heap
  // (glibc's mallopt) lets the next utterance reuse it.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  Input in(list_rxfilename);
  SynthListStats stats;
  std::vector<NumberedLine> lines;
  std::string text;
  for (int64 n = 1; std::getline(in.Stream(), text); ++n) {
    SynthLine line;
    if (!ParseSynthLine(text, voice_per_line, &line)) {
      LK_WARN << list_rxfilename << " line " << n << ": expected '<utt> "
              << (voice_per_line ? "<voice> " : "") << "<rate> <pitch> <text...>', got: " << text;
      ++stats.num_fail;
      continue;
    }
    lines.push_back({n, line});
  }
  if (!fresh_per_voice) {
    SpeakLines(list_rxfilename, lines, 0, lines.size(), synth, outputs, timings, &stats);
    return stats;
  }
  for (size_t b = 0, e; b < lines.size(); b = e) {
    for (e = b + 1; e < lines.size() && lines[e].line.voice == lines[b].line.voice; ++e) {
    }
    SpeakLinesInChild(list_rxfilename, lines, b, e, synth, outputs, timings, &stats);
  }
  return stats;
}

void SynthListOptions::Register(OptionsItf *opts) {
  opts->Register("sample-rate", &sample_rate,
                 "sample rate of the WAV files in <wav-dir>, Hz");
  opts->Register("sample-rate-2", &sample_rate_2,
                 "sample rate of the WAV files in <wav-dir-2>, Hz");
  opts->Register("voice-per-line", &voice_per_line,
                 "list lines name their voice: <utt> <voice> <rate> <pitch> "
                 "<text...> ('-' for --voice)");
}

std::vector<WaveOutput> SynthListOptions::Outputs(
    const std::string &wav_dir, const std::string &wav_dir_2) const {
  std::vector<WaveOutput> outputs{{sample_rate, wav_dir}};
  if (!wav_dir_2.empty()) outputs.push_back({sample_rate_2, wav_dir_2});
  for (const WaveOutput &o : outputs)
    if (o.sample_rate < 8000 || o.sample_rate > 192000)
      LK_ERR << "--sample-rate" << (&o == &outputs[0] ? "" : "-2")
             << " must be in 8000..192000 Hz, got " << o.sample_rate;
  return outputs;
}

std::string SynthListOptions::Summary(const SynthListStats &st,
                                      const std::string &engine,
                                      const std::vector<WaveOutput> &outputs) {
  std::ostringstream os;
  os << "synthesized " << st.num_done << " utterances (" << st.seconds
     << " s of audio), " << st.num_fail << " failed; " << engine
     << ", WAV at " << outputs[0].sample_rate << " Hz";
  if (outputs.size() > 1) os << " and " << outputs[1].sample_rate << " Hz";
  return os.str();
}

}  // namespace lipkit
