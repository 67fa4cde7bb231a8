// tts/synth-list.cc
#include "tts/synth-list.h"

#include <malloc.h>

#include <ostream>
#include <sstream>

#include "base/log.h"
#include "feat/resample.h"
#include "feat/wave-reader.h"
#include "matrix/matrix-common.h"
#include "util/kaldi-io.h"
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

SynthListStats SynthesizeList(const std::string &list_rxfilename, bool voice_per_line,
                              const SynthFunction &synth, const std::vector<WaveOutput> &outputs,
                              std::ostream *timings) {
  // Every utterance allocates and frees audio buffers of some hundred KB
  // (the engine's stream, the resampled copies, the WAV bytes). glibc would
  // map and unmap each one, and the page faults of touching them again took
  // a quarter of espeak-synth's time; keeping freed memory in the heap
  // (glibc's mallopt) lets the next utterance reuse it.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  Input in(list_rxfilename);
  SynthListStats stats;
  std::string text;
  std::vector<int16> samples;
  std::vector<PhonemeEvent> events;
  for (int64 n = 1; std::getline(in.Stream(), text); ++n) {
    SynthLine line;
    if (!ParseSynthLine(text, voice_per_line, &line)) {
      LK_WARN << list_rxfilename << " line " << n << ": expected '<utt> "
              << (voice_per_line ? "<voice> " : "") << "<rate> <pitch> <text...>', got: " << text;
      ++stats.num_fail;
      continue;
    }
    int32 rate = 0;
    try {
      rate = synth(line, &samples, &events);
      WriteSynthWaves(line.utt, samples, rate, outputs);
    } catch (const std::exception &e) {
      LK_WARN << list_rxfilename << " line " << n << ": utterance " << line.utt << ": " << e.what();
      ++stats.num_fail;
      continue;
    }
    *timings << line.utt << ' ' << samples.size() << ' ' << rate;
    for (const PhonemeEvent &e : events) *timings << ' ' << e.phoneme << ' ' << e.start_sample;
    *timings << '\n';
    stats.seconds += static_cast<double>(samples.size()) / rate;
    ++stats.num_done;
  }
  return stats;
}

}  // namespace lipkit
