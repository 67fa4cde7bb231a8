// tts/synth-list.h: what the speech synthesizers of src/tts share: the text
// list they read, the WAV files and the phoneme timing lines they write.
#ifndef LIPKIT_TTS_SYNTH_LIST_H_
#define LIPKIT_TTS_SYNTH_LIST_H_

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "base/types.h"

namespace lipkit {

/// One phoneme as a synthesizer reports it: its name in the engine's own
/// phone set (pauses start with '_' for espeak-ng, are "pau" for flite) and
/// where it starts in the synthesizer's audio, in samples at its own rate.
struct PhonemeEvent {
  std::string phoneme;
  int32 start_sample = 0;
};

/// One line of a synthesis list: "<utt> <rate> <pitch> <text...>", or with a
/// voice per line "<utt> <voice> <rate> <pitch> <text...>". Rate and pitch
/// are the engine's own units, kept as text; "-" means the option (for the
/// voice too).
struct SynthLine {
  std::string utt, voice = "-", rate, pitch, text;
};

/// Splits a list line; false if a field or the text is missing.
bool ParseSynthLine(const std::string &line, bool voice_per_line, SynthLine *out);

/// A number field of a list line (rate or pitch); throws naming `what` if
/// it is not one.
int32 SynthLineInt(const std::string &value, const char *what);
float SynthLineFloat(const std::string &value, const char *what);

/// A set of WAV files: 16-bit mono <dir>/<utt>.wav at sample_rate Hz.
struct WaveOutput {
  int32 sample_rate = 16000;
  std::string dir;
};

class OptionsItf;
struct SynthListStats;

/// The options and outputs both synthesizer programs share: the rates of
/// <wav-dir> and the optional <wav-dir-2>, and --voice-per-line.
struct SynthListOptions {
  int32 sample_rate = 16000;
  int32 sample_rate_2 = 48000;
  bool voice_per_line = false;
  void Register(OptionsItf *opts);
  /// <wav-dir> at --sample-rate and, if `wav_dir_2` is not empty, at
  /// --sample-rate-2; throws for a rate outside 8000..192000 Hz.
  std::vector<WaveOutput> Outputs(const std::string &wav_dir,
                                  const std::string &wav_dir_2) const;
  /// The program's summary line: utterances, seconds, failures, the
  /// engine's options `engine` and the WAV rates of `outputs`.
  static std::string Summary(const SynthListStats &st, const std::string &engine,
                             const std::vector<WaveOutput> &outputs);
};

/// Writes `samples` (16-bit, at synth_rate Hz) to each output as
/// <dir>/<utt>.wav, resampled by libsoxr (feat/resample.h) where the rates
/// differ; each file is written atomically. Throws if one cannot be written.
void WriteSynthWaves(const std::string &utt, const std::vector<int16> &samples,
                     int32 synth_rate, const std::vector<WaveOutput> &outputs);

/// Synthesizes one list line: fills the audio and the phonemes in order
/// (each starting inside the audio) and returns the audio's sample rate.
/// Throws on a bad line value or an engine failure.
using SynthFunction = std::function<int32(const SynthLine &line, std::vector<int16> *samples,
                                          std::vector<PhonemeEvent> *events)>;

struct SynthListStats {
  int32 num_done = 0;
  int32 num_fail = 0;
  double seconds = 0;  // audio made, in seconds
};

/// Reads the list `list_rxfilename` line by line, synthesizes each line with
/// `synth`, writes its WAVs to every output and one timing line to `timings`:
/// "<utt> <num-samples> <sample-rate> (<phoneme> <start-sample>)...", counted
/// in the synthesizer's own stream. A line that fails (bad format, engine
/// error, unwritable file) is a warning naming the list, line and utterance,
/// and is counted; the others go on. Sets glibc's malloc to keep freed
/// memory (see the .cc): meant for a program's main loop.
/// With fresh_per_voice, each run of consecutive lines of one voice is
/// spoken in a child process forked from this one (the engine initialized
/// once, here): a voice then sounds as in a process of its own, whatever
/// was spoken before, for engines that carry state from one utterance to
/// the next (espeak-ng), without starting the program again. The list is
/// read whole before anything is spoken.
SynthListStats SynthesizeList(const std::string &list_rxfilename, bool voice_per_line,
                              const SynthFunction &synth, const std::vector<WaveOutput> &outputs,
                              std::ostream *timings, bool fresh_per_voice = false);

}  // namespace lipkit

#endif  // LIPKIT_TTS_SYNTH_LIST_H_
