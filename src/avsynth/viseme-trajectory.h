// avsynth/viseme-trajectory.h -- ground-truth blendshape trajectories of the
// synthetic audio-visual world, driven by phone timings.
//
// Speech: each phone segment i has a viseme target T_ik for blendshape k
// (conf/visemes.txt) and a dominance function (Cohen and Massaro 1993)
//   D_ik(t) = a_i * w_ik * exp(-theta * max(0, |t - c_i| - p * h_i)^c),
// with c_i the segment's centre, h_i its half duration, p the plateau
// fraction, theta = decay_i * theta_anticipation before the centre and
// decay_i * theta_carryover after it, and w_ik = 1 for shapes the phone names and
// --unspecified-weight for the others.  The trajectory is the dominance-
// weighted mean of the targets,
//   x_k(t) = sum_i D_ik(t) T_ik / (r + sum_i D_ik(t)),
// where the rest dominance r pulls the face back to neutral far from any
// phone.  So lips start closing for a "p" before it begins, rounding
// spreads across neighbouring consonants, and nothing jumps.
//
// Speech-independent motion (what audio cannot predict): blinks, brow
// raises, smiles and slow head motion, each a seeded random process.
//
// Time: video frame t is the instant t / frame_rate seconds, the same
// instant as audio feature frame t of compute-lmfb --frame-rate.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_AVSYNTH_VISEME_TRAJECTORY_H_
#define LIPKIT_AVSYNTH_VISEME_TRAJECTORY_H_

#include <map>
#include <string>
#include <vector>

#include "base/types.h"
#include "bsc/bsc-names.h"
#include "matrix/matrix-common.h"
#include "util/options-itf.h"

namespace lipkit {

/// One phone of an utterance, times in seconds.
struct PhoneSegment {
  std::string phone;
  double start = 0.0;
  double end = 0.0;
};

/// Reads a CTM of phones ("utt channel start duration phone" per line) into
/// per-utterance segment lists in time order.  Phone labels are normalised
/// by NormalizePhone().  Errors name the file and line (bad numbers,
/// negative durations, overlapping segments).
void ReadPhoneCtm(const std::string &rxfilename,
                  std::map<std::string, std::vector<PhoneSegment>> *ctm);

/// "AH0" -> "AH", "t_B" -> "T", "sil" -> "SIL", "<unk>"/"spn" -> "SPN".
std::string NormalizePhone(const std::string &phone);

/// Viseme targets and dominances per phone.
class VisemeTable {
 public:
  struct Entry {
    float dominance = 1.0f;
    float decay = 1.0f;  // multiplies theta: how local the phone is
    std::vector<std::pair<int32, float>> targets;  // (column, target)
  };
  /// Reads a table such as conf/visemes.txt; blendshape names are mapped to
  /// columns of `names`.  Errors name the file, line and the bad name.
  static VisemeTable Read(const std::string &rxfilename, const BscNames &names);
  static VisemeTable Parse(const std::string &text, const std::string &source,
                           const BscNames &names);
  /// The entry of a normalised phone; throws naming the phone if absent.
  const Entry &Lookup(const std::string &phone) const;
  bool Has(const std::string &phone) const { return entries_.count(phone) > 0; }
  /// Columns that some phone names (the speech-driven shapes).
  const std::vector<int32> &SpeechColumns() const { return speech_columns_; }

 private:
  std::map<std::string, Entry> entries_;
  std::vector<int32> speech_columns_;
  std::string source_;
};

struct CoarticulationOptions {
  float theta_anticipation = 14.0f;  // 1/s: reach before the centre
  float theta_carryover = 20.0f;     // 1/s: reach after the centre
  float exponent = 1.0f;             // c in exp(-theta * tau^c)
  float plateau = 0.6f;              // fraction of the half duration at full dominance
  float unspecified_weight = 0.25f;  // dominance factor for shapes a phone does not name
  float rest_dominance = 0.02f;      // pull toward neutral far from phones
  float articulation_scale = 1.0f;   // speaker style: scales every target
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// Speech-driven BSCs of one utterance: num_frames x names.Dim(), values in
/// [0, 1]; columns not in the viseme table stay 0.
MatrixF SynthesizeSpeechBsc(const std::vector<PhoneSegment> &segments,
                            const VisemeTable &table,
                            const CoarticulationOptions &opts,
                            int32 num_bsc, int32 num_frames, double frame_rate);

struct MotionOptions {
  float blink_rate = 0.25f;        // blinks per second (Poisson)
  float brow_rate = 0.08f;         // brow raises per second
  float smile_rate = 0.04f;        // smiles per second
  float head_rotation_deg = 2.5f;  // typical head rotation amplitude
  float head_translation_mm = 4.0f;
  // Distance of the head from the camera along -z (the camera looks along
  // -z), as bsc-synth-trajectory places it, so the poses render as they are.
  float head_distance_mm = 600.0f;
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// Adds blinks, brow raises and smiles to *bsc (num_frames x names.Dim(),
/// clamped to [0, 1]) and writes a smooth head pose (num_frames x 6:
/// rotation vector in radians, translation in mm) to *head_pose.  The
/// random streams are seeded by `seed` and the utterance key, so each
/// utterance is reproducible whatever order it is processed in.
void AddSpeechIndependentMotion(const MotionOptions &opts,
                                const BscNames &names, double frame_rate,
                                uint64 seed, const std::string &key,
                                MatrixF *bsc, MatrixF *head_pose);

}  // namespace lipkit

#endif  // LIPKIT_AVSYNTH_VISEME_TRAJECTORY_H_
