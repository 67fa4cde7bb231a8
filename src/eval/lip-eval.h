// eval/lip-eval.h -- scores predicted blendshape coefficients on the lips of
// a face model, utterance by utterance (bsc-eval-lips is a loop over this).
//
// Per utterance both the reference and the prediction are evaluated on the
// mesh (face/lip-metrics.h); the frames are classed from the phone timings
// (middle of bilabials, middle of vowels, pauses of at least --min-pause)
// or, for recordings without phone timings, from a voice activity decision
// (runs of unvoiced frames of at least --min-pause are pauses, voiced
// frames are speech).  With no reference at hand (a real recording), pass
// the prediction as its own reference: the "pred" figures are then the
// prediction's closure and opening.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_EVAL_LIP_EVAL_H_
#define LIPKIT_EVAL_LIP_EVAL_H_

#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "avsynth/viseme-trajectory.h"
#include "base/types.h"
#include "bsc/bsc-names.h"
#include "face/blendshape-model.h"
#include "face/lip-metrics.h"
#include "matrix/matrix-common.h"
#include "util/options-itf.h"

namespace lipkit {

struct LipEvalOptions {
  LipMetricsOptions metrics;
  std::string bilabials = "P,B,M";
  std::string pause_phones = "SIL,SPN";
  std::string vowels = "AA,AE,AH,AO,AW,AY,EH,ER,EY,IH,IY,OW,OY,UH,UW";
  double frame_rate = 60.0;    ///< frames per second (frame t is t / rate)
  double core = 0.5;           ///< middle fraction of bilabials and vowels scored
  double pause_margin = 0.05;  ///< seconds at each end of a pause not scored
  double min_pause = 0.15;     ///< seconds: shorter pauses are not scored
  int32 length_tolerance = 2;  ///< frames by which the archives may differ
  bool ref_all_shapes = false;
  void Register(OptionsItf *opts);
  void Validate() const;
};

class LipEvaluator {
 public:
  /// `model_name` names the model in messages.  Throws if no predicted
  /// shape is in the model or the landmarks are out of range.
  LipEvaluator(const LipEvalOptions &opts, const BlendshapeModel &model,
               const std::string &model_name, const BscNames &ref_names,
               const BscNames &pred_names);
  int32 NumLipVertices() const { return static_cast<int32>(lip_verts_.size()); }
  int32 NumMatchedShapes() const { return num_matched_; }

  /// Scores one utterance and adds it to the totals; returns its mean lip
  /// vertex error (mm).  `phones` (may be null) gives bilabials, vowels and
  /// (without `voiced`) pauses; `voiced` (may be null; one entry per frame,
  /// within the length tolerance) gives pauses and speech frames.  If
  /// `opening_pred` is non-null it receives the prediction's mouth opening
  /// per frame (mm).  Throws, adding nothing, on a column count or length
  /// mismatch.
  double Add(const MatrixF &ref, const MatrixF &pred,
             const std::vector<PhoneSegment> *phones, const VectorF *voiced,
             VectorF *opening_pred = nullptr);

  const LipMetricsAccumulator &Totals() const { return acc_; }

  /// "name value" lines: lip-vertex-error-mm, mouth-opening-corr, then with
  /// phones the bilabial, vowel and pause figures and with voice activity
  /// the pause and speech figures (NaN printed as "nan").
  void WriteSummary(bool with_phones, bool with_vad, std::ostream &os) const;

 private:
  LipEvalOptions opts_;
  const BlendshapeModel &model_;
  BscNames ref_names_, pred_names_;
  std::vector<int32> pred_map_, ref_map_, lip_verts_;
  int32 num_matched_ = 0, open_upper_ = 0, open_lower_ = 0;
  std::set<std::string> bil_set_, pause_set_, vowel_set_;
  LipMetricsAccumulator acc_;
};

/// Pause intervals (seconds) from a voice activity decision at `frame_rate`:
/// each run of frames with voiced(t) <= 0.5 becomes [first / rate,
/// (last + 1) / rate].
std::vector<TimeInterval> VadPauses(const VectorF &voiced, double frame_rate);

}  // namespace lipkit

#endif  // LIPKIT_EVAL_LIP_EVAL_H_
