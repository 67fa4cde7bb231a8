// tts/espeak-synth.h: speech and phoneme timings from espeak-ng.
#ifndef LIPKIT_TTS_ESPEAK_SYNTH_H_
#define LIPKIT_TTS_ESPEAK_SYNTH_H_

#include <string>
#include <vector>

#include "base/types.h"
#include "tts/synth-list.h"
#include "util/options-itf.h"

namespace lipkit {

struct EspeakSynthOptions {
  std::string voice = "en-us";  // voice name, with a variant: "en+f2" ("en" is British English)
  int32 rate = 175;             // words per minute (espeak-ng: 80..450)
  int32 pitch = 50;             // base pitch, 0..99
  int32 pitch_range = 50;       // intonation range, 0..99
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// Synthesizes text with espeak-ng. espeak-ng keeps global state, so only
/// one EspeakSynthesizer may exist at a time (checked). It also carries
/// state from one utterance to the next (its echo and waveform generator
/// continue), so an utterance's samples depend on what this process spoke
/// before it: the same list in the same order gives the same audio.
class EspeakSynthesizer {
 public:
  EspeakSynthesizer();
  ~EspeakSynthesizer();
  EspeakSynthesizer(const EspeakSynthesizer &) = delete;
  EspeakSynthesizer &operator=(const EspeakSynthesizer &) = delete;

  /// Output sample rate in Hz (22050 for espeak-ng's own voices).
  int32 SampleRate() const { return sample_rate_; }

  /// Speaks `text` (UTF-8). `samples` gets 16-bit mono audio at SampleRate();
  /// `events` the phonemes in order (mnemonics as `espeak-ng -x` prints
  /// them, pauses starting with '_'), the first starting at or after 0 and
  /// each before the end of the audio. Throws on an unknown voice.
  void Synthesize(const std::string &text, const EspeakSynthOptions &opts,
                  std::vector<int16> *samples,
                  std::vector<PhonemeEvent> *events);

 private:
  int32 sample_rate_ = 0;
};

}  // namespace lipkit

#endif  // LIPKIT_TTS_ESPEAK_SYNTH_H_
