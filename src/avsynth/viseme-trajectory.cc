// avsynth/viseme-trajectory.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "avsynth/viseme-trajectory.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <random>
#include <sstream>

#include "base/log.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

// ------------------------------------------------------------------ CTM

std::string NormalizePhone(const std::string &phone) {
  std::string p = phone;
  size_t us = p.find('_');
  if (us != std::string::npos && us > 0) p = p.substr(0, us);
  while (!p.empty() && std::isdigit(static_cast<unsigned char>(p.back())))
    p.pop_back();
  for (char &c : p) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (p == "SIL" || p == "SILENCE" || p == "SP" || p == "PAU" || p == "H#")
    return "SIL";
  if (p == "SPN" || p == "<UNK>" || p == "NSN" || p == "UNK") return "SPN";
  return p;
}

void ReadPhoneCtm(const std::string &rxfilename,
                  std::map<std::string, std::vector<PhoneSegment>> *ctm) {
  std::istringstream is(ReadWholeFile(rxfilename));
  ctm->clear();
  std::string line;
  int64 lineno = 0;
  while (std::getline(is, line)) {
    ++lineno;
    std::vector<std::string> f;
    SplitStringToVector(line, " \t", true, &f);
    if (f.empty()) continue;
    std::string where = " on line " + std::to_string(lineno) + " of " +
                        PrintableRxfilename(rxfilename);
    if (f.size() < 5)
      LK_ERR << "Expected 'utt channel start duration phone'" << where
             << ", got '" << line << "'";
    PhoneSegment s;
    double dur;
    if (!ConvertStringToReal(f[2], &s.start) || !ConvertStringToReal(f[3], &dur) ||
        !std::isfinite(s.start) || !std::isfinite(dur))
      LK_ERR << "Bad start or duration" << where << ": '" << line << "'";
    if (s.start < 0 || dur < 0)
      LK_ERR << "Negative start or duration" << where << ": '" << line << "'";
    s.end = s.start + dur;
    s.phone = NormalizePhone(f[4]);
    std::vector<PhoneSegment> &v = (*ctm)[f[0]];
    if (!v.empty() && s.start < v.back().end - 1e-4)
      LK_ERR << "Phone " << f[4] << " of utterance " << f[0] << where
             << " starts at " << s.start << " s, before the previous phone ends ("
             << v.back().end << " s): segments must be in time order";
    v.push_back(s);
  }
}

// ---------------------------------------------------------- VisemeTable

VisemeTable VisemeTable::Read(const std::string &rxfilename,
                              const BscNames &names) {
  return Parse(ReadWholeFile(rxfilename), PrintableRxfilename(rxfilename),
               names);
}

VisemeTable VisemeTable::Parse(const std::string &text,
                               const std::string &source,
                               const BscNames &names) {
  VisemeTable t;
  t.source_ = source;
  std::istringstream is(text);
  std::string line;
  int64 lineno = 0;
  std::vector<bool> used(names.Dim(), false);
  while (std::getline(is, line)) {
    ++lineno;
    size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::vector<std::string> f;
    SplitStringToVector(line, " \t", true, &f);
    if (f.empty()) continue;
    std::string where = " on line " + std::to_string(lineno) + " of " + source;
    std::string phone = NormalizePhone(f[0]);
    if (t.entries_.count(phone))
      LK_ERR << "Phone " << phone << " listed twice" << where;
    Entry e;
    for (size_t i = 1; i < f.size(); i++) {
      size_t eq = f[i].find('=');
      if (eq == std::string::npos)
        LK_ERR << "Expected name=value, got '" << f[i] << "'" << where;
      std::string name = f[i].substr(0, eq);
      float v;
      if (!ConvertStringToReal(f[i].substr(eq + 1), &v) || !std::isfinite(v))
        LK_ERR << "Bad value in '" << f[i] << "'" << where;
      if (name == "dominance" || name == "decay") {
        if (v <= 0) LK_ERR << name << " must be positive" << where;
        if (name == "decay" && v < 0.5) LK_ERR << "decay must be >= 0.5" << where;
        (name == "dominance" ? e.dominance : e.decay) = v;
        continue;
      }
      if (v < 0 || v > 1)
        LK_ERR << "Target " << name << "=" << v << where << " is outside [0, 1]";
      int32 col = names.Index(name);
      if (col < 0)
        LK_ERR << "Unknown blendshape name '" << name << "'" << where
               << " (names come from " << names.Source() << ")";
      e.targets.push_back({col, v});
      used[col] = true;
    }
    t.entries_[phone] = e;
  }
  if (!t.entries_.count("SIL"))
    LK_ERR << "Viseme table " << source << " has no SIL entry";
  for (int32 c = 0; c < names.Dim(); c++)
    if (used[c]) t.speech_columns_.push_back(c);
  return t;
}

const VisemeTable::Entry &VisemeTable::Lookup(const std::string &phone) const {
  auto it = entries_.find(phone);
  if (it == entries_.end())
    LK_ERR << "Phone '" << phone << "' is not in the viseme table " << source_;
  return it->second;
}

// ------------------------------------------------------- coarticulation

void CoarticulationOptions::Register(OptionsItf *opts) {
  opts->Register("theta-anticipation", &theta_anticipation,
                 "Decay rate (1/s) of a phone's dominance before its centre");
  opts->Register("theta-carryover", &theta_carryover,
                 "Decay rate (1/s) of a phone's dominance after its centre");
  opts->Register("dominance-exponent", &exponent,
                 "Exponent c of the dominance function exp(-theta*tau^c)");
  opts->Register("plateau", &plateau,
                 "Fraction of a phone's half duration at full dominance");
  opts->Register("unspecified-weight", &unspecified_weight,
                 "Dominance factor for shapes a phone does not name");
  opts->Register("rest-dominance", &rest_dominance,
                 "Dominance of the neutral face far from any phone");
  opts->Register("articulation-scale", &articulation_scale,
                 "Speaker style: scales every viseme target");
}

void CoarticulationOptions::Validate() const {
  if (theta_anticipation <= 0 || theta_carryover <= 0 || exponent <= 0)
    LK_ERR << "--theta-anticipation, --theta-carryover and "
              "--dominance-exponent must be positive";
  if (plateau < 0 || plateau > 1) LK_ERR << "--plateau must be in [0, 1]";
  if (unspecified_weight < 0 || rest_dominance < 0 || articulation_scale < 0)
    LK_ERR << "--unspecified-weight, --rest-dominance and "
              "--articulation-scale must be non-negative";
}

MatrixF SynthesizeSpeechBsc(const std::vector<PhoneSegment> &segments,
                            const VisemeTable &table,
                            const CoarticulationOptions &opts, int32 num_bsc,
                            int32 num_frames, double frame_rate) {
  opts.Validate();
  LK_ASSERT(frame_rate > 0 && num_frames >= 0);
  const std::vector<int32> &cols = table.SpeechColumns();
  MatrixF out = MatrixF::Zero(num_frames, num_bsc);
  std::vector<const VisemeTable::Entry *> entries;
  for (const PhoneSegment &s : segments) entries.push_back(&table.Lookup(s.phone));
  // Per phone and speech column: the weight w_ik and the target T_ik.
  std::vector<std::vector<float>> w(segments.size()), tgt(segments.size());
  for (size_t i = 0; i < segments.size(); i++) {
    w[i].assign(cols.size(), opts.unspecified_weight);
    tgt[i].assign(cols.size(), 0.0f);
    for (const auto &ct : entries[i]->targets) {
      size_t k = std::lower_bound(cols.begin(), cols.end(), ct.first) - cols.begin();
      w[i][k] = 1.0f;
      tgt[i][k] = std::min(1.0f, ct.second * opts.articulation_scale);
    }
  }
  std::vector<double> num(cols.size()), den(cols.size());
  // Dominance below this is negligible; it bounds the phones visited.
  const double kReach = 12.0;
  size_t first = 0;
  for (int32 t = 0; t < num_frames; t++) {
    double time = t / frame_rate;
    std::fill(num.begin(), num.end(), 0.0);
    std::fill(den.begin(), den.end(), opts.rest_dominance);
    while (first < segments.size() &&
           segments[first].end + 2 * kReach / opts.theta_carryover < time)
      first++;
    for (size_t i = first; i < segments.size(); i++) {
      const PhoneSegment &s = segments[i];
      // (decay >= 0.5 is assumed for this bound; smaller is rejected below)
      if (s.start - 2 * kReach / opts.theta_anticipation > time) break;
      double centre = 0.5 * (s.start + s.end);
      double half = 0.5 * (s.end - s.start);
      double tau = std::max(0.0, std::fabs(time - centre) - opts.plateau * half);
      double theta = entries[i]->decay *
                     (time < centre ? opts.theta_anticipation : opts.theta_carryover);
      double d = entries[i]->dominance *
                 std::exp(-theta * std::pow(tau, static_cast<double>(opts.exponent)));
      for (size_t k = 0; k < cols.size(); k++) {
        num[k] += d * w[i][k] * tgt[i][k];
        den[k] += d * w[i][k];
      }
    }
    for (size_t k = 0; k < cols.size(); k++)
      out(t, cols[k]) = static_cast<float>(
          std::min(1.0, std::max(0.0, den[k] > 0 ? num[k] / den[k] : 0.0)));
  }
  return out;
}

// ------------------------------------------------------------- motion

void MotionOptions::Register(OptionsItf *opts) {
  opts->Register("blink-rate", &blink_rate, "Blinks per second");
  opts->Register("brow-rate", &brow_rate, "Brow raises per second");
  opts->Register("smile-rate", &smile_rate, "Smiles per second");
  opts->Register("head-rotation-deg", &head_rotation_deg,
                 "Typical amplitude of head rotation (degrees)");
  opts->Register("head-translation-mm", &head_translation_mm,
                 "Typical amplitude of head translation (mm)");
  opts->Register("head-distance-mm", &head_distance_mm,
                 "Distance of the head from the camera (the pose's translation "
                 "is (0, 0, -distance) plus the motion), mm");
}

void MotionOptions::Validate() const {
  if (blink_rate < 0 || brow_rate < 0 || smile_rate < 0 ||
      head_rotation_deg < 0 || head_translation_mm < 0 || head_distance_mm < 0)
    LK_ERR << "Motion rates, amplitudes and the head distance must be non-negative";
}

namespace {

// FNV-1a of the key, mixed with the seed: one stream per utterance.
uint64 StreamSeed(uint64 seed, const std::string &key) {
  uint64 h = 1469598103934665603ULL ^ (seed * 0x9E3779B97F4A7C15ULL);
  for (unsigned char c : key) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

// Uniform in [0, 1) from the top 53 bits: the same numbers with any
// standard library (std::uniform_real_distribution is not portable).
double Uniform(std::mt19937_64 *rng) {
  return ((*rng)() >> 11) * (1.0 / 9007199254740992.0);
}

// Raised-cosine bump: 0 outside [start, start + rise + hold + fall].
double Bump(double t, double start, double rise, double hold, double fall) {
  double x = t - start;
  if (x <= 0) return 0.0;
  if (x < rise) return 0.5 - 0.5 * std::cos(M_PI * x / rise);
  x -= rise;
  if (x < hold) return 1.0;
  x -= hold;
  if (x < fall) return 0.5 + 0.5 * std::cos(M_PI * x / fall);
  return 0.0;
}

struct Event {
  double start, rise, hold, fall, amplitude;
};

std::vector<Event> PoissonEvents(std::mt19937_64 *rng, double rate,
                                 double duration, double rise_lo,
                                 double rise_hi, double hold_lo, double hold_hi,
                                 double amp_lo, double amp_hi) {
  std::vector<Event> ev;
  if (rate <= 0) return ev;
  double t = -std::log(1.0 - Uniform(rng)) / rate;
  while (t < duration) {
    Event e;
    e.start = t;
    e.rise = rise_lo + (rise_hi - rise_lo) * Uniform(rng);
    e.hold = hold_lo + (hold_hi - hold_lo) * Uniform(rng);
    e.fall = e.rise * (1.2 + 0.6 * Uniform(rng));
    e.amplitude = amp_lo + (amp_hi - amp_lo) * Uniform(rng);
    ev.push_back(e);
    t += e.rise + e.hold + e.fall - std::log(1.0 - Uniform(rng)) / rate;
  }
  return ev;
}

void AddEvents(const std::vector<Event> &ev, const std::vector<int32> &cols,
               double frame_rate, MatrixF *bsc) {
  for (const Event &e : ev) {
    int32 t0 = std::max<int32>(0, static_cast<int32>(std::floor(e.start * frame_rate)));
    int32 t1 = std::min<int32>(
        bsc->rows(),
        static_cast<int32>(std::ceil((e.start + e.rise + e.hold + e.fall) * frame_rate)) + 1);
    for (int32 t = t0; t < t1; t++) {
      double v = e.amplitude * Bump(t / frame_rate, e.start, e.rise, e.hold, e.fall);
      for (int32 c : cols) {
        float &x = (*bsc)(t, c);
        // Combine like two muscles pulling the same way: never past 1.
        x = static_cast<float>(1.0 - (1.0 - x) * (1.0 - v));
      }
    }
  }
}

std::vector<int32> Columns(const BscNames &names,
                           const std::vector<std::string> &wanted) {
  std::vector<int32> cols;
  for (const std::string &n : wanted) {
    int32 c = names.Index(n);
    if (c >= 0) cols.push_back(c);
  }
  return cols;
}

}  // namespace

void AddSpeechIndependentMotion(const MotionOptions &opts,
                                const BscNames &names, double frame_rate,
                                uint64 seed, const std::string &key,
                                MatrixF *bsc, MatrixF *head_pose) {
  opts.Validate();
  LK_ASSERT(bsc->cols() == names.Dim());
  std::mt19937_64 rng(StreamSeed(seed, key));
  int32 num_frames = bsc->rows();
  double duration = num_frames / frame_rate;
  // Blinks: about 70 ms closing, 30 ms closed, 100-150 ms opening.
  AddEvents(PoissonEvents(&rng, opts.blink_rate, duration, 0.06, 0.09, 0.02,
                          0.05, 0.85, 1.0),
            Columns(names, {"eyeBlinkLeft", "eyeBlinkRight"}), frame_rate, bsc);
  AddEvents(PoissonEvents(&rng, opts.brow_rate, duration, 0.15, 0.3, 0.3, 0.9,
                          0.25, 0.6),
            Columns(names, {"browInnerUp", "browOuterUpLeft", "browOuterUpRight"}),
            frame_rate, bsc);
  AddEvents(PoissonEvents(&rng, opts.smile_rate, duration, 0.3, 0.6, 0.5, 2.0,
                          0.2, 0.45),
            Columns(names, {"mouthSmileLeft", "mouthSmileRight", "cheekSquintLeft",
                            "cheekSquintRight"}),
            frame_rate, bsc);
  // Head: per axis a sum of three slow sinusoids with random frequencies
  // (0.05-0.6 Hz), phases and weights; smooth and never drifting away.
  head_pose->setZero(num_frames, 6);
  for (int32 axis = 0; axis < 6; axis++) {
    double amp = axis < 3 ? opts.head_rotation_deg * M_PI / 180.0
                          : opts.head_translation_mm;
    if (axis == 2) amp *= 0.5;  // less roll than pitch and yaw
    double f[3], ph[3], a[3];
    for (int j = 0; j < 3; j++) {
      f[j] = 0.05 + 0.55 * Uniform(&rng);
      ph[j] = 2 * M_PI * Uniform(&rng);
      a[j] = amp * (0.3 + 0.7 * Uniform(&rng)) / 1.7;
    }
    for (int32 t = 0; t < num_frames; t++) {
      double time = t / frame_rate, v = 0;
      for (int j = 0; j < 3; j++) v += a[j] * std::sin(2 * M_PI * f[j] * time + ph[j]);
      (*head_pose)(t, axis) = static_cast<float>(v);
    }
  }
  head_pose->col(5).array() -= opts.head_distance_mm;
  *bsc = bsc->cwiseMax(0.0f).cwiseMin(1.0f);
}

}  // namespace lipkit
