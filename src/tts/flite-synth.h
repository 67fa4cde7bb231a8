// tts/flite-synth.h: speech and phone timings from flite, in process.
#ifndef LIPKIT_TTS_FLITE_SYNTH_H_
#define LIPKIT_TTS_FLITE_SYNTH_H_

#include <map>
#include <string>
#include <vector>

#include "base/types.h"
#include "tts/synth-list.h"
#include "util/options-itf.h"

namespace lipkit {

struct FliteSynthOptions {
  std::string voice = "slt";    // slt, awb, rms (clustergen, 16 kHz), kal16 (diphone, 16 kHz), kal (8 kHz)
  float duration_stretch = 0;   // flite's duration_stretch (1.2: 20% slower); 0 keeps the voice's own
  float f0_mean = 0;            // flite's int_f0_target_mean in Hz; 0 keeps the voice's own
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// Synthesizes text with flite's US English voices, linked in (Debian's
/// flite1-dev). Voices are loaded on first use and kept. flite keeps global
/// state (its lexicon and language modules), so only one FliteSynthesizer
/// may exist at a time (checked).
class FliteSynthesizer {
 public:
  FliteSynthesizer();
  ~FliteSynthesizer();
  FliteSynthesizer(const FliteSynthesizer &) = delete;
  FliteSynthesizer &operator=(const FliteSynthesizer &) = delete;

  /// Speaks `text` (lower case reads best: flite spells out some words in
  /// capitals). `samples` gets 16-bit mono audio; `events` the phones of the
  /// utterance's Segment relation in order (flite's phone names, "pau" for
  /// pauses), each starting where the one before ended (flite's `end`
  /// feature, what `flite -psdur` prints), the first at 0, clipped to the
  /// audio (the diphone voices cut the final pause short). Returns the
  /// sample rate in Hz. Throws on an unknown voice or empty text.
  int32 Synthesize(const std::string &text, const FliteSynthOptions &opts,
                   std::vector<int16> *samples, std::vector<PhonemeEvent> *events);

  /// The voices this build can load.
  static std::vector<std::string> VoiceNames();

 private:
  struct Voice;
  Voice *GetVoice(const std::string &name);
  std::map<std::string, Voice *> voices_;
};

}  // namespace lipkit

#endif  // LIPKIT_TTS_FLITE_SYNTH_H_
