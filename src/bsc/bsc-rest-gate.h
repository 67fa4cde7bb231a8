// bsc/bsc-rest-gate.h -- brings the face to rest where nobody speaks.
//
// A network trained on speech predicts something for every frame; in the
// pauses of real recordings (breath, room noise, a telephone line) that is
// often a half-open mouth.  The gate takes a per-frame voice activity
// decision (compute-vad at the BSC rate) and multiplies the coefficients
// by a gain that is 1 in speech and falls to 0 (the neutral, closed face)
// in pauses:
//   1. pauses shorter than min_silence seconds count as speech (the closure
//      of a stop or a short gap between words must not shut the mouth);
//   2. in a longer pause the gain falls with the distance d (frames) to the
//      nearest speech frame, a raised cosine over ramp seconds:
//      g = (1 + cos(pi * min(d / ramp_frames, 1))) / 2, so the mouth closes
//      smoothly after speech and opens smoothly before it.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BSC_BSC_REST_GATE_H_
#define LIPKIT_BSC_BSC_REST_GATE_H_

#include <string>
#include <utility>
#include <vector>

#include "base/types.h"
#include "bsc/bsc-names.h"
#include "bsc/bsc-postprocess.h"
#include "matrix/matrix-common.h"
#include "util/options-itf.h"

namespace lipkit {

struct BscRestGateOptions {
  float min_silence = 0.15f;  ///< seconds; shorter pauses count as speech
  float ramp = 0.1f;          ///< seconds over which the gain falls to 0
  float frame_rate = 60.0f;   ///< frames per second of the BSCs and the VAD
  /// Registers --vad-min-silence, --vad-ramp, --vad-frame-rate.
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// The closure gate: where a per-frame decision says the lips close (an
/// acoustic model's bilabials, compute-vad-from-posteriors with the p, b, m
/// phones: 0 there, 1 elsewhere) the gain is 0, whatever the run's length,
/// and it falls to 0 over `ramp` seconds (rounded to whole frames) at each
/// run's ends (the first and last frames of a run take the ramp's values).
struct BscClosureGateOptions {
  float ramp = 0.034f;        ///< seconds; about 2 frames at 60 fps
  float frame_rate = 60.0f;   ///< frames per second (the rest gate's)
  /// Registers --closure-ramp.
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// Runs of pause frames of a voice activity decision (voiced(t) <= 0.5),
/// each as [first, end) frame indices, in order.
std::vector<std::pair<Eigen::Index, Eigen::Index>> UnvoicedRuns(const VectorF &voiced);

/// Per-frame gain in [0, 1] from voiced (1 speech, 0 pause, one entry per
/// frame; any value above 0.5 is speech).  With no voiced frame at all the
/// gain is 0 everywhere.
void ComputeRestGate(const BscRestGateOptions &opts, const VectorF &voiced,
                     VectorF *gain);

/// The closure gate's gain from `open` (1 where the lips may be apart, 0
/// where they close; above 0.5 is open): ComputeRestGate() with no minimum
/// length and opts.ramp.
void ComputeClosureGate(const BscClosureGateOptions &opts, const VectorF &open,
                        VectorF *gain);

/// The closure gate's pose from "name=value,name=value" (e.g. the PP line
/// of conf/visemes_arkit.txt, comma-separated): a vector over `names`, 0 for
/// the shapes it does not name.  Empty: the neutral face.  Throws, naming the
/// entry, on a name not in `names`, a repeat or a value outside [0, 1].
VectorF ParseClosurePose(const std::string &spec, const BscNames &names);

/// bsc.row(t) = gain(t) bsc.row(t) + (1 - gain(t)) pose: where the closure
/// gate's gain falls, the face moves to the closure pose.  Tolerates gain
/// lengths as ApplyRestGate() does.
void ApplyClosureGate(const VectorF &gain, const VectorF &pose, int32 tolerance,
                      MatrixF *bsc);

/// PostprocessBsc() with both gates, either of which may be null: the
/// closure gate (towards `pose`) then the rest gate go in after the scaling
/// and before the clamping (so a clamped peak still falls smoothly).
void PostprocessBscGated(const BscPostprocessOptions &opts,
                         const VectorD &scales, const VectorF *rest_gain,
                         const VectorF *closure_gain, const VectorF &pose,
                         int32 tolerance, const MatrixF &in, MatrixF *out);

/// bsc.row(t) *= gain(t).  gain may be up to `tolerance` frames shorter or
/// longer than bsc (a different framing of the same audio): missing frames
/// take its last value.  Throws otherwise.
void ApplyRestGate(const VectorF &gain, int32 tolerance, MatrixF *bsc);


}  // namespace lipkit

#endif  // LIPKIT_BSC_BSC_REST_GATE_H_
