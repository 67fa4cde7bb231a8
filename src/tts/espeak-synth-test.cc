// tts/espeak-synth-test.cc
#include "tts/espeak-synth.h"

#include <gtest/gtest.h>

#include "base/log.h"

namespace lipkit {
namespace {

// One synthesizer for the whole program: espeak-ng is global state.
EspeakSynthesizer &Synth() {
  static EspeakSynthesizer synth;
  return synth;
}

TEST(EspeakSynthesizer, PhonemesLieInsideTheAudioInOrder) {
  std::vector<int16> samples;
  std::vector<PhonemeEvent> events;
  EspeakSynthOptions opts;
  Synth().Synthesize("the cat sat on the mat", opts, &samples, &events);
  EXPECT_EQ(Synth().SampleRate(), 22050);
  // About a second and a half of speech at 175 words per minute.
  EXPECT_GT(samples.size(), 0.8 * 22050);
  EXPECT_LT(samples.size(), 3.0 * 22050);
  int32 non_pause = 0;
  for (size_t i = 0; i < events.size(); ++i) {
    if (i > 0) {
      EXPECT_GE(events[i].start_sample, events[i - 1].start_sample) << i;
    }
    EXPECT_LE(events[i].start_sample, static_cast<int32>(samples.size()));
    if (events[i].phoneme[0] != '_') ++non_pause;
  }
  // DH @ k a t s a t 0 n D @ m a t: 15 phonemes.
  EXPECT_EQ(non_pause, 15);
}

TEST(EspeakSynthesizer, SlowerRateGivesLongerAudioAndLaterPhonemes) {
  std::vector<int16> fast, slow;
  std::vector<PhonemeEvent> ef, es;
  EspeakSynthOptions opts;
  opts.rate = 250;
  Synth().Synthesize("seven eight nine", opts, &fast, &ef);
  opts.rate = 120;
  Synth().Synthesize("seven eight nine", opts, &slow, &es);
  ASSERT_EQ(ef.size(), es.size());
  EXPECT_GT(slow.size(), 1.5 * fast.size());
  EXPECT_GT(es.back().start_sample, 1.5 * ef.back().start_sample);
}

TEST(EspeakSynthesizer, UnknownVoiceIsAnError) {
  std::vector<int16> samples;
  std::vector<PhonemeEvent> events;
  EspeakSynthOptions opts;
  opts.voice = "no-such-voice";
  EXPECT_THROW(Synth().Synthesize("hello", opts, &samples, &events), Error);
}

TEST(EspeakSynthOptions, ValidateRejectsOutOfRange) {
  EspeakSynthOptions opts;
  opts.pitch = 120;
  EXPECT_THROW(opts.Validate(), Error);
  opts.pitch = 50;
  opts.rate = 10;
  EXPECT_THROW(opts.Validate(), Error);
}

}  // namespace
}  // namespace lipkit
