// feat/voice-activity-detection.h -- Kaldi's energy-based voice activity
// detection (compute-vad): a frame is voiced when enough frames around it
// have a log energy above a threshold relative to the utterance's mean;
// and the model-based decision: where an acoustic model puts its posterior
// mass on silence.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FEAT_VOICE_ACTIVITY_DETECTION_H_
#define LIPKIT_FEAT_VOICE_ACTIVITY_DETECTION_H_

#include <vector>

#include "base/types.h"
#include "matrix/matrix-common.h"
#include "util/options-itf.h"

namespace lipkit {

/// Options of compute-vad (Kaldi's names and defaults).  The threshold is
/// vad_energy_threshold + vad_energy_mean_scale * (mean log energy of the
/// utterance), so with a mean scale the decision follows the recording's
/// level rather than an absolute one.
struct VadEnergyOptions {
  float vad_energy_threshold = 5.0f;      ///< log energy, added to the scaled mean
  float vad_energy_mean_scale = 0.5f;     ///< >= 0; 0: absolute threshold
  int32 vad_frames_context = 0;           ///< frames each side that vote
  float vad_proportion_threshold = 0.6f;  ///< in (0, 1): share of votes needed
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// voiced(t) is 1 or 0 for each row of feats, whose column 0 is the log
/// energy (MFCCs with --use-energy=true, Kaldi's default).  Throws if feats
/// has no column or a non-finite log energy (naming the frame).  An empty
/// matrix gives an empty vector.
void ComputeVadEnergy(const VadEnergyOptions &opts, const MatrixF &feats,
                      VectorF *voiced);

/// Options of the model-based decision (nnet-silence-vad): a frame is
/// voiced when the acoustic model's posterior mass on silence, averaged over
/// a centred window, is below a threshold.
struct VadPosteriorOptions {
  float silence_threshold = 0.5f;  ///< in (0, 1): unvoiced at or above it
  int32 window = 5;                ///< frames averaged, odd, >= 1
  /// Frames by which each run of class frames (voiced 0) is widened on both
  /// sides after the decision (0: none).
  int32 dilate = 0;
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// voiced(t) is 1 or 0 for each row of `posteriors` (frames x pdfs, rows
/// summing to about 1, e.g. an acoustic model's softmax output): the mass on
/// the columns marked in `is_silence` (one flag per column), averaged over
/// opts.window frames centred on t (fewer at the ends), is compared with
/// opts.silence_threshold; then every run of frames at or above it is
/// widened by opts.dilate frames on each side.  Throws if the flags do not match the columns or
/// a posterior is negative, above 1 + 1e-3 or not finite (naming the frame
/// and pdf).  *silence gets the averaged silence mass per frame if not null.
void ComputeVadPosteriors(const VadPosteriorOptions &opts,
                          const MatrixF &posteriors,
                          const std::vector<bool> &is_silence, VectorF *voiced,
                          VectorF *silence = nullptr);

}  // namespace lipkit

#endif  // LIPKIT_FEAT_VOICE_ACTIVITY_DETECTION_H_
