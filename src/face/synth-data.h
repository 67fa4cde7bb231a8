// face/synth-data.h -- synthetic ground truth: BSC and head-pose
// trajectories, and rendered RGB-D utterance directories.
//
// RGB-D utterance directory (the input of bsc-fit-rgbd and
// bsc-personalize; see the README):
//   intrinsics.txt        camera file (face/geometry.h: ReadCameraFile)
//   frames.txt            one line per colour frame: "<index> <time-s> <has-depth 0|1>"
//   color/NNNNNN.png      8-bit RGB colour frame (index zero-padded to 6)
//   depth/NNNNNN.png      16-bit depth, depth_scale mm per unit, 0 = no data,
//                         for the frames whose has-depth is 1
//   landmarks.ark         Kaldi matrix archive, one entry keyed by the
//                         utterance id: T x 2L (u0 v0 u1 v1 ... in pixels),
//                         a row of NaN where no face was detected
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FACE_SYNTH_DATA_H_
#define LIPKIT_FACE_SYNTH_DATA_H_

#include <string>
#include <vector>

#include "face/blendshape-model.h"
#include "face/face-render.h"
#include "util/options-itf.h"

namespace lipkit {

struct TrajectoryOptions {
  float frame_rate = 60.0f;        ///< frames per second
  float event_rate = 0.12f;        ///< activations per second per shape
  float jaw_rate = 2.5f;           ///< jawOpen activations per second (speech)
  float max_rotation = 8.0f;       ///< degrees, head rotation amplitude
  float max_translation = 15.0f;   ///< mm, head translation amplitude
  float distance = 600.0f;         ///< mm, head distance from the camera
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// A smooth random BSC trajectory (T x n, in [0, 1]: raised-cosine
/// activations at random times, more often for jawOpen, blinks short) and
/// head pose (T x 6: small rotations and translations about a frontal pose
/// `distance` in front of the camera).
void SynthesizeTrajectory(const std::vector<std::string> &names, int32 num_frames,
                          const TrajectoryOptions &opts, uint32 seed, MatrixF *bsc,
                          MatrixF *pose);

/// Everything needed to read one utterance directory.
struct RgbdUtterance {
  std::string dir, key;
  Camera cam;
  std::vector<double> times;
  std::vector<bool> has_depth;
  MatrixF landmarks;  ///< T x 2L, NaN rows where no face was detected
  int32 NumFrames() const { return static_cast<int32>(times.size()); }
  std::string ColorPath(int32 t) const;
  std::string DepthPath(int32 t) const;
};

/// Reads intrinsics.txt, frames.txt and landmarks.ark of `dir`; the
/// landmark archive must hold `key` with one row per frame.  Throws naming
/// the file and what was expected.
void ReadRgbdUtterance(const std::string &dir, const std::string &key, RgbdUtterance *utt);

struct SynthRgbdOptions {
  int32 depth_every = 2;   ///< a depth frame every N colour frames (60 -> 30 fps)
  bool write_color = true;
  float frame_rate = 60.0f;  ///< colour frames per second
  SensorNoiseOptions noise;
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// Renders a trajectory (bsc T x n, pose T x 6) of `model` into an
/// utterance directory `dir` (created), with landmarks keyed by `key`.
void WriteSyntheticUtterance(const BlendshapeModel &model, const MatrixF &bsc,
                             const MatrixF &pose, const Camera &cam,
                             const SynthRgbdOptions &opts, uint32 seed,
                             const std::string &dir, const std::string &key);

}  // namespace lipkit

#endif  // LIPKIT_FACE_SYNTH_DATA_H_
