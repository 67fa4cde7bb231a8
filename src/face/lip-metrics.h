// face/lip-metrics.h -- how well predicted blendshape coefficients move the
// lips: errors measured on the mesh rather than on the coefficients.
//
// MAE over coefficients treats every shape alike, but a viewer sees the
// lips.  These metrics evaluate both the reference and the predicted BSCs on
// a face model and compare the resulting lip geometry:
//  - lip vertex error: per frame the largest Euclidean distance between the
//    reference and the predicted position over the lip vertices, averaged
//    over frames (millimetres);
//  - mouth opening: how far the inner upper lip midpoint lies above the
//    inner lower lip midpoint (two landmarks; y is up in lipkit's models),
//    0 when the lips touch or press into each other (a linear model lets
//    mouthClose push them through), and its Pearson correlation between
//    reference and prediction;
//  - lip closure: a frame is "closed" when the opening is below a threshold;
//    the share of closed frames at bilabial phones (p, b, m) and in pauses,
//    where lips ought to be shut, for the prediction and the reference;
//  - lip opening: a frame is "open" when the opening is at least --open-mm;
//    the share of open frames in the middle of vowels and, with a voice
//    activity decision, over all speech frames.  Closure alone can be had by
//    never opening the mouth; the two together cannot.
//
// Lip vertices are those of the neutral mesh inside the outer lip contour
// (a ring of landmarks, seen along the camera axis) and not more than
// --lip-depth-mm behind the contour, which leaves the mouth cavity and the
// teeth out.  Landmark indices default to lipkit's generic model, which
// numbers the mouth as the iBUG 68-point scheme does (outer contour 48..59,
// inner upper lip 60..62, inner lower lip 63..65).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FACE_LIP_METRICS_H_
#define LIPKIT_FACE_LIP_METRICS_H_

#include <string>
#include <vector>

#include "base/types.h"
#include "face/blendshape-model.h"
#include "matrix/matrix-common.h"
#include "util/options-itf.h"
#include "util/text-utils.h"

namespace lipkit {

struct LipMetricsOptions {
  std::string lip_landmarks = "48:59";   // landmark indices of the outer lip contour, in order
  std::string opening_landmarks = "61,64";  // inner upper and inner lower lip midpoints
  float lip_depth_mm = 8.0f;   // vertices further behind the contour are not lips
  float closed_mm = 2.0f;      // an opening below this is a closed mouth (jawOpen 1 opens about 23 mm)
  float open_mm = 3.0f;        // an opening of at least this is an open mouth
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// The lip vertices of `model` as described above: neutral vertices inside
/// the polygon of the contour landmarks (x-y plane) and within `depth_mm`
/// behind the contour's backmost point.  Throws if a landmark index is out
/// of range, the contour has fewer than 3 points, or no vertex is selected.
std::vector<int32> SelectLipVertices(const BlendshapeModel &model,
                                     const std::vector<int32> &contour_landmarks,
                                     float depth_mm);

/// Per-frame lip geometry of one utterance.
struct LipFrames {
  VectorF max_error;      // T: max over lip vertices of |v_ref - v_pred|, mm
  VectorF opening_ref;    // T: mouth opening of the reference, mm
  VectorF opening_pred;   // T: of the prediction
};

/// Evaluates the model at every frame of `ref` and `pred` (both T x
/// model.NumShapes(), columns in the model's order) over `lip_vertices` and
/// the two opening vertices (mesh vertex indices, not landmark indices).
/// Throws on a size mismatch or a non-finite coefficient (naming the frame).
void ComputeLipFrames(const BlendshapeModel &model,
                      const std::vector<int32> &lip_vertices,
                      int32 opening_upper_vertex, int32 opening_lower_vertex,
                      const MatrixF &ref, const MatrixF &pred, LipFrames *out);

/// A time interval in seconds.
struct TimeInterval {
  double start = 0.0, end = 0.0;
};

/// Frame classes of LipMetricsAccumulator::Add.
enum LipFrameClass : int32 {
  kLipOther = 0,
  kLipBilabial = 1,  ///< middle of p, b, m: lips should be closed
  kLipPause = 2,     ///< inside a pause: lips should be closed
  kLipVowel = 3,     ///< middle of a vowel: lips should be apart
  kLipSpeech = 4     ///< other voiced frames (voice activity): mostly apart
};

/// Frame classes: frame t (the instant t / frame_rate) is kLipBilabial when
/// it lies in the middle `core` fraction of a bilabial interval, else
/// kLipVowel in the middle `core` fraction of a vowel interval, else
/// kLipPause in a pause interval at least `pause_margin` seconds from both
/// its ends, else kLipOther.
std::vector<int32> ClassifyLipFrames(const std::vector<TimeInterval> &bilabials,
                                     const std::vector<TimeInterval> &pauses,
                                     int32 num_frames, double frame_rate,
                                     double core, double pause_margin,
                                     const std::vector<TimeInterval> &vowels = {});

/// Sums over utterances, and the summary figures.
struct LipMetricsAccumulator {
  double frames = 0, sum_max_error = 0;
  // Pearson correlation of the openings, pooled over all frames.
  double sum_r = 0, sum_p = 0, sum_rr = 0, sum_pp = 0, sum_rp = 0;
  double bilabial_frames = 0, bilabial_closed_pred = 0, bilabial_closed_ref = 0;
  double pause_frames = 0, pause_closed_pred = 0, pause_closed_ref = 0;
  double vowel_frames = 0, vowel_open_pred = 0, vowel_open_ref = 0;
  // Speech frames of the voice activity, vowels and bilabials included.
  double speech_frames = 0, speech_open_pred = 0, speech_open_ref = 0;

  /// Adds one utterance's frames.  `frame_class` (empty, or one entry per
  /// frame) holds LipFrameClass values; `voiced` (empty, or one entry per
  /// frame) marks the speech frames of a voice activity decision.
  void Add(const LipFrames &f, const std::vector<int32> &frame_class,
           float closed_mm, float open_mm = 3.0f,
           const std::vector<bool> &voiced = {});
  double LipVertexError() const { return frames > 0 ? sum_max_error / frames : 0.0; }
  /// NaN when either opening is constant or there are under 2 frames.
  double OpeningCorrelation() const;
  double BilabialClosurePred() const;
  double BilabialClosureRef() const;
  double PauseClosurePred() const;
  double PauseClosureRef() const;
  double VowelOpeningPred() const;
  double VowelOpeningRef() const;
  double SpeechOpeningPred() const;
  double SpeechOpeningRef() const;
};

}  // namespace lipkit

#endif  // LIPKIT_FACE_LIP_METRICS_H_
