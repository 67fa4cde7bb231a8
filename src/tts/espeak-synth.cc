// tts/espeak-synth.cc
#include "tts/espeak-synth.h"

#include <espeak-ng/speak_lib.h>

#include <atomic>
#include <cstring>
#include <sstream>

#include "base/log.h"

namespace lipkit {

namespace {

std::atomic<bool> g_in_use{false};

struct Collector {
  std::vector<int16> *samples;
  std::vector<PhonemeEvent> *events;
  int32 sample_rate;
};

// espeak-ng hands over audio in blocks, each with the events inside it. The
// event's `sample` field counts samples from the start of the message (its
// `audio_position` is the same point rounded to milliseconds), so that is
// what the timings use.
int OnSynth(short *wav, int num_samples, espeak_EVENT *ev) {
  Collector *c = nullptr;
  for (espeak_EVENT *e = ev; e != nullptr && e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    c = static_cast<Collector *>(e->user_data);
    if (c == nullptr) continue;
    if (e->type == espeakEVENT_PHONEME) {
      PhonemeEvent p;
      p.phoneme.assign(e->id.string, strnlen(e->id.string, sizeof(e->id.string)));
      p.start_sample = e->sample;
      c->events->push_back(p);
    }
  }
  if (c == nullptr && ev != nullptr) c = static_cast<Collector *>(ev->user_data);
  if (c != nullptr && wav != nullptr && num_samples > 0)
    c->samples->insert(c->samples->end(), wav, wav + num_samples);
  return 0;
}

}  // namespace

void EspeakSynthOptions::Register(OptionsItf *opts) {
  opts->Register("voice", &voice, "espeak-ng voice, optionally with a variant: en-us+m3, en+f2 (en is British English)");
  opts->Register("rate", &rate, "speaking rate in words per minute, 80..450");
  opts->Register("pitch", &pitch, "base pitch, 0..99");
  opts->Register("pitch-range", &pitch_range, "intonation range, 0..99");
}

std::string EspeakSynthOptions::ToString() const {
  std::ostringstream os;
  os << "voice=" << voice << " rate=" << rate << " pitch=" << pitch << " pitch-range=" << pitch_range;
  return os.str();
}

void EspeakSynthOptions::Validate() const {
  if (voice.empty()) LK_ERR << "--voice is empty";
  if (rate < 80 || rate > 450) LK_ERR << "--rate must be in 80..450 words per minute, got " << rate;
  if (pitch < 0 || pitch > 99) LK_ERR << "--pitch must be in 0..99, got " << pitch;
  if (pitch_range < 0 || pitch_range > 99)
    LK_ERR << "--pitch-range must be in 0..99, got " << pitch_range;
}

EspeakSynthesizer::EspeakSynthesizer() {
  if (g_in_use.exchange(true)) LK_ERR << "only one EspeakSynthesizer may exist at a time";
  sample_rate_ = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                                   espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
  if (sample_rate_ <= 0) {
    g_in_use = false;
    LK_ERR << "espeak-ng failed to initialize (is espeak-ng-data installed?)";
  }
  espeak_SetSynthCallback(OnSynth);
}

EspeakSynthesizer::~EspeakSynthesizer() {
  espeak_Terminate();
  g_in_use = false;
}

void EspeakSynthesizer::Synthesize(const std::string &text, const EspeakSynthOptions &opts,
                                   std::vector<int16> *samples,
                                   std::vector<PhonemeEvent> *events) {
  opts.Validate();
  samples->clear();
  events->clear();
  if (espeak_SetVoiceByName(opts.voice.c_str()) != EE_OK)
    LK_ERR << "espeak-ng has no voice '" << opts.voice << "' (see espeak-ng --voices)";
  espeak_SetParameter(espeakRATE, opts.rate, 0);
  espeak_SetParameter(espeakPITCH, opts.pitch, 0);
  espeak_SetParameter(espeakRANGE, opts.pitch_range, 0);
  Collector c{samples, events, sample_rate_};
  espeak_ERROR err = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0,
                                  espeakCHARS_UTF8, nullptr, &c);
  if (err != EE_OK) LK_ERR << "espeak-ng could not synthesize '" << text << "' (error " << err << ")";
  // In synchronous mode espeak_Synth returns when every sample has been
  // handed over. espeak_Synchronize is not called: it only asks espeak-ng's
  // command thread (idle here) under a lock, which a forked child
  // (SynthesizeList's fresh_per_voice) must not take.
  // Events and audio come from one stream; an event past the audio would
  // mean the two disagree.
  for (const PhonemeEvent &e : *events) {
    if (e.start_sample < 0 || e.start_sample > static_cast<int32>(samples->size()))
      LK_ERR << "espeak-ng reported phoneme " << e.phoneme << " at sample " << e.start_sample
             << ", outside the " << samples->size() << " samples of '" << text << "'";
  }
}

}  // namespace lipkit
