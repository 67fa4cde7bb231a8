// tts/flite-synth.cc
#include "tts/flite-synth.h"

#include <flite/flite.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "base/log.h"

// The voices' registration functions (libflite_cmu_us_*.so); flite's headers
// do not declare them, its own main() declares them the same way.
extern "C" {
cst_voice *register_cmu_us_slt(const char *voxdir);
void unregister_cmu_us_slt(cst_voice *v);
cst_voice *register_cmu_us_awb(const char *voxdir);
void unregister_cmu_us_awb(cst_voice *v);
cst_voice *register_cmu_us_rms(const char *voxdir);
void unregister_cmu_us_rms(cst_voice *v);
cst_voice *register_cmu_us_kal16(const char *voxdir);
void unregister_cmu_us_kal16(cst_voice *v);
cst_voice *register_cmu_us_kal(const char *voxdir);
void unregister_cmu_us_kal(cst_voice *v);
}

namespace lipkit {

namespace {

std::atomic<bool> g_in_use{false};

struct VoiceEntry {
  const char *name;
  cst_voice *(*reg)(const char *);
  void (*unreg)(cst_voice *);
};

const VoiceEntry kVoices[] = {
    {"slt", register_cmu_us_slt, unregister_cmu_us_slt},
    {"awb", register_cmu_us_awb, unregister_cmu_us_awb},
    {"rms", register_cmu_us_rms, unregister_cmu_us_rms},
    {"kal16", register_cmu_us_kal16, unregister_cmu_us_kal16},
    {"kal", register_cmu_us_kal, unregister_cmu_us_kal},
};

const VoiceEntry *FindVoice(const std::string &name) {
  for (const VoiceEntry &v : kVoices)
    if (name == v.name) return &v;
  return nullptr;
}

}  // namespace

// A voice and its own settings of the two features the options change, so
// that an option of 0 leaves the voice exactly as flite loads it.
struct FliteSynthesizer::Voice {
  const VoiceEntry *entry = nullptr;
  cst_voice *voice = nullptr;
  bool has_f0_mean = false, has_stretch = false;
  float own_f0_mean = 0, own_stretch = 0;
};

namespace {

// Sets a voice feature to `value`, or back to the voice's own when value is 0.
void SetOrRestore(cst_voice *v, const char *name, float value, bool has_own, float own) {
  if (value > 0) {
    flite_feat_set_float(v->features, name, value);
  } else if (has_own) {
    flite_feat_set_float(v->features, name, own);
  } else {
    feat_remove(v->features, name);
  }
}

}  // namespace

void FliteSynthOptions::Register(OptionsItf *opts) {
  opts->Register("voice", &voice, "flite voice: slt, awb, rms, kal16 (16 kHz) or kal (8 kHz)");
  opts->Register("duration-stretch", &duration_stretch,
                 "flite's duration_stretch: above 1 slower, below faster (0.25..4); 0 keeps the voice's own");
  opts->Register("f0-mean", &f0_mean,
                 "mean pitch in Hz (flite's int_f0_target_mean, 40..500); 0 keeps the voice's own");
}

std::string FliteSynthOptions::ToString() const {
  std::ostringstream os;
  os << "voice=" << voice << " duration-stretch=" << duration_stretch << " f0-mean=" << f0_mean;
  return os.str();
}

void FliteSynthOptions::Validate() const {
  if (FindVoice(voice) == nullptr) {
    std::ostringstream names;
    for (const VoiceEntry &v : kVoices) names << ' ' << v.name;
    LK_ERR << "flite has no voice '" << voice << "' (voices:" << names.str() << ")";
  }
  if (!(duration_stretch == 0 || (duration_stretch >= 0.25f && duration_stretch <= 4.0f)))
    LK_ERR << "--duration-stretch must be 0 (the voice's own) or in 0.25..4, got " << duration_stretch;
  if (!(f0_mean == 0 || (f0_mean >= 40 && f0_mean <= 500)))
    LK_ERR << "--f0-mean must be 0 (the voice's own) or in 40..500 Hz, got " << f0_mean;
}

FliteSynthesizer::FliteSynthesizer() {
  if (g_in_use.exchange(true)) LK_ERR << "only one FliteSynthesizer may exist at a time";
  flite_init();
}

FliteSynthesizer::~FliteSynthesizer() {
  for (auto &kv : voices_) {
    kv.second->entry->unreg(kv.second->voice);
    delete kv.second;
  }
  g_in_use = false;
}

std::vector<std::string> FliteSynthesizer::VoiceNames() {
  std::vector<std::string> names;
  for (const VoiceEntry &v : kVoices) names.push_back(v.name);
  return names;
}

FliteSynthesizer::Voice *FliteSynthesizer::GetVoice(const std::string &name) {
  auto it = voices_.find(name);
  if (it != voices_.end()) return it->second;
  const VoiceEntry *entry = FindVoice(name);
  if (entry == nullptr) LK_ERR << "flite has no voice '" << name << "'";
  cst_voice *v = entry->reg(nullptr);
  if (v == nullptr) LK_ERR << "flite could not load voice '" << name << "'";
  Voice *voice = new Voice;
  voice->entry = entry;
  voice->voice = v;
  voice->has_f0_mean = feat_present(v->features, "int_f0_target_mean");
  if (voice->has_f0_mean) voice->own_f0_mean = feat_float(v->features, "int_f0_target_mean");
  voice->has_stretch = feat_present(v->features, "duration_stretch");
  if (voice->has_stretch) voice->own_stretch = feat_float(v->features, "duration_stretch");
  voices_[name] = voice;
  return voice;
}

int32 FliteSynthesizer::Synthesize(const std::string &text, const FliteSynthOptions &opts,
                                   std::vector<int16> *samples,
                                   std::vector<PhonemeEvent> *events) {
  opts.Validate();
  samples->clear();
  events->clear();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) LK_ERR << "the text is empty";
  Voice *voice = GetVoice(opts.voice);
  // What `flite --setf` does: the features go on the voice, so both are set
  // (or restored) for every utterance.
  SetOrRestore(voice->voice, "duration_stretch", opts.duration_stretch, voice->has_stretch,
               voice->own_stretch);
  SetOrRestore(voice->voice, "int_f0_target_mean", opts.f0_mean, voice->has_f0_mean,
               voice->own_f0_mean);
  // flite's excitation for unvoiced speech draws from rand(): reseeding
  // gives every utterance the audio the flite program makes for it alone,
  // whatever was spoken before in this process.
  std::srand(1);
  cst_utterance *utt = flite_synth_text(text.c_str(), voice->voice);
  if (utt == nullptr) LK_ERR << "flite could not synthesize '" << text << "'";
  const cst_wave *w = utt_wave(utt);
  if (w == nullptr || cst_wave_num_channels(w) != 1 || cst_wave_sample_rate(w) <= 0) {
    delete_utterance(utt);
    LK_ERR << "flite gave no mono audio for '" << text << "'";
  }
  const int32 rate = cst_wave_sample_rate(w);
  const int32 n = cst_wave_num_samples(w);
  samples->assign(cst_wave_samples(w), cst_wave_samples(w) + n);
  double start = 0;
  for (const cst_item *s = utt_rel_head(utt, "Segment"); s != nullptr; s = item_next(s)) {
    PhonemeEvent e;
    e.phoneme = item_feat_string(s, "name");
    e.start_sample = static_cast<int32>(std::min<double>(std::floor(start * rate + 0.5), n));
    events->push_back(e);
    start = item_feat_float(s, "end");
  }
  delete_utterance(utt);
  if (events->empty()) LK_ERR << "flite gave no phones for '" << text << "'";
  return rate;
}

}  // namespace lipkit
