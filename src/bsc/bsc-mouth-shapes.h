// bsc/bsc-mouth-shapes.h -- ARKit blendshape coefficients to the mouth
// shapes of 2D animation, as Rhubarb Lip Sync writes them.
//
// The shapes are the Hanna-Barbera / Preston Blair mouth chart in Rhubarb
// Lip Sync's letters: six basic shapes, which every character has,
//   A  closed mouth, slight pressure between the lips (M, B, P)
//   B  slightly open mouth, clenched teeth (most consonants, EE)
//   C  open mouth (EH as in men, AE as in bat)
//   D  wide open mouth (AA as in father)
//   E  slightly rounded mouth (AO as in off, ER as in bird)
//   F  puckered lips (UW as in you, OW as in show, W)
// and three optional extended ones,
//   G  upper teeth on the lower lip (F, V)
//   H  tongue raised behind the upper teeth (long L)
//   X  idle, the mouth at rest (pauses)
// A character without an extended shape gets Rhubarb's basic stand-in for
// it (G -> A, H -> C, X -> A; Rhubarb's getBasicShape), as Rhubarb's
// --extendedShapes does.
//
// Per frame, the shape is that of the nearest pose in a prototype table
// (conf/mouth_shapes_arkit.txt, the format of bsc/bsc-weight-table.h): each
// line is a labelled ARKit pose, "<shape>[:<tag>] <arkit-shape>=<w> ...",
// so a shape may have several poses (B has a dozen consonants); shapes a
// line does not name are 0 (a line without shapes is the neutral face).
// The distance is Euclidean over the ARKit shapes some line names; other
// input columns (eyes, brows) are ignored, and table shapes the input lacks
// count as 0.  The table must give a pose for each basic shape; an extended
// shape without a pose is never chosen.
//
// Then runs shorter than a minimum hold are merged away, shortest first:
// each goes to the neighbour whose shape is nearer to its frames (the sum
// of the frames' distances to that shape's nearest pose; on a tie the
// earlier neighbour), equal neighbours joining.  The runs become cues in
// whole centiseconds, Rhubarb's time unit: a boundary after frame k-1 is at
// floor(100 k / frame_rate) cs, so the last cue ends at the duration
// truncated to 0.01 s, as Rhubarb's does; a cue that this leaves empty is
// dropped (only a run shorter than 0.01 s can be: above 100 fps, with a
// hold under 0.01 s).
//
// The writers reproduce Rhubarb 1.x's tsv, json and xml exporters byte for
// byte (times "%.2f" of whole centiseconds; json strings escaped as
// Rhubarb's escapeJsonString does, non-ASCII as \uXXXX of UTF-16; xml as
// Boost.PropertyTree's write_xml with 2-space indentation does).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BSC_BSC_MOUTH_SHAPES_H_
#define LIPKIT_BSC_BSC_MOUTH_SHAPES_H_

#include <array>
#include <ostream>
#include <string>
#include <vector>

#include "base/types.h"
#include "bsc/bsc-names.h"
#include "matrix/matrix-common.h"

namespace lipkit {

/// Rhubarb's shapes, in its order.
enum class MouthShape { A = 0, B, C, D, E, F, G, H, X };
constexpr int32 kNumMouthShapes = 9;

/// 'A' .. 'H', 'X'.
char MouthShapeLetter(MouthShape s);
/// The shape of an upper-case letter; false if it is none.
bool MouthShapeFromLetter(char c, MouthShape *s);
/// True for G, H and X.
bool IsExtendedMouthShape(MouthShape s);
/// Rhubarb's basic stand-in: G -> A, H -> C, X -> A; basic shapes are
/// their own.
MouthShape BasicMouthShape(MouthShape s);

/// Which shapes a character has: the six basic ones always, and the
/// extended ones chosen.
class MouthShapeSet {
 public:
  /// All nine (Rhubarb's default, --extendedShapes=GHX).
  MouthShapeSet();
  /// From --extended-shapes: letters G, H, X in any order and case, each at
  /// most once ("" is the basic six).  Throws on anything else, naming it.
  static MouthShapeSet FromExtended(const std::string &letters);

  bool Has(MouthShape s) const { return has_[static_cast<int>(s)]; }
  /// `s` if the set has it, else its basic stand-in.
  MouthShape Convert(MouthShape s) const {
    return Has(s) ? s : BasicMouthShape(s);
  }
  /// The extended letters in the set, in G, H, X order ("GHX", "").
  std::string ExtendedLetters() const;

 private:
  std::array<bool, kNumMouthShapes> has_;
};

/// The labelled poses of a table such as conf/mouth_shapes_arkit.txt.
class MouthShapeTable {
 public:
  /// Reads an rxfilename; errors name the file and line.
  static MouthShapeTable Read(const std::string &rxfilename);
  /// Parses the text of a table; `source` is used in messages.  Throws on a
  /// label that is not "<shape>" or "<shape>:<tag>" with an upper-case
  /// shape letter, on an ARKit name that is not one (suggesting the right
  /// case), on a weight outside [0, 1], on a basic shape without a pose,
  /// and on the format errors of WeightTable::Parse.
  static MouthShapeTable Parse(const std::string &text,
                               const std::string &source);

  int32 NumPoses() const { return static_cast<int32>(labels_.size()); }
  /// Each pose's label as written ("B:IY") and its shape.
  const std::vector<std::string> &Labels() const { return labels_; }
  const std::vector<MouthShape> &PoseShapes() const { return pose_shapes_; }
  /// The ARKit shapes some pose names, in order of first use.
  const std::vector<std::string> &Shapes() const { return shapes_; }
  /// Shapes().size() x NumPoses(): column p is pose p.
  const MatrixD &Poses() const { return poses_; }
  /// True if some pose has shape `s`.
  bool HasPoseFor(MouthShape s) const;
  const std::string &Source() const { return source_; }

 private:
  std::vector<std::string> labels_;
  std::vector<MouthShape> pose_shapes_;
  std::vector<std::string> shapes_;
  MatrixD poses_;
  std::string source_;
};

/// Per-frame distances of BSC frames (columns named by `input`) to the
/// table's poses, and the shapes they give.
class MouthShapeClassifier {
 public:
  MouthShapeClassifier(const MouthShapeTable &table, const BscNames &input);

  int32 InputDim() const { return input_dim_; }
  /// Table shapes the input lacks (they count as 0).
  const std::vector<std::string> &MissingShapes() const { return missing_; }
  /// Input columns no pose uses (left out of the distance).
  const std::vector<std::string> &IgnoredShapes() const { return ignored_; }
  int32 NumUsedShapes() const { return num_used_; }

  /// *cost is bsc.rows() x kNumMouthShapes: for each frame and shape of
  /// `set`, the distance to the nearest pose whose shape `set` converts to
  /// it (so without X, A's cost is that of the nearer of the A and X
  /// poses); +infinity for shapes no pose gives.  Throws, naming the frame
  /// (0-based) and column, on a value that is not finite, and on a column
  /// count other than InputDim().
  void Costs(const MatrixF &bsc, const MouthShapeSet &set,
             MatrixD *cost) const;

 private:
  int32 input_dim_ = 0;
  int32 num_used_ = 0;
  MatrixD poses_;              // shapes x poses
  std::vector<MouthShape> pose_shapes_;
  std::vector<int32> column_;  // shape k's input column, or -1 (missing)
  std::vector<std::string> missing_, ignored_, input_names_;
};

/// The cheapest shape of each frame (row of `cost`); ties go to the first
/// in A .. H, X order.  Throws if a row has no finite cost.
std::vector<MouthShape> CheapestShapes(const MatrixD &cost);

/// A run of frames [begin, end) with one shape.
struct MouthRun {
  MouthShape shape;
  int32 begin, end;
  bool operator==(const MouthRun &o) const {
    return shape == o.shape && begin == o.begin && end == o.end;
  }
};

/// Equal neighbours merged: the runs of a per-frame labelling.
std::vector<MouthRun> MergeMouthRuns(const std::vector<MouthShape> &frames);

/// Merges away runs shorter than `min_frames` (see the top of this file):
/// afterwards every run has at least min_frames frames, unless there is
/// only one, and neighbours differ.  `cost` is frames x kNumMouthShapes as
/// from Costs().  min_frames <= 1 changes nothing.
std::vector<MouthRun> EnforceMinHold(const std::vector<MouthRun> &runs,
                                     const MatrixD &cost, int32 min_frames);

/// Frames for a hold of `seconds` at `frame_rate`: ceil(seconds *
/// frame_rate), within 1e-9 (0.05 s at 60 fps is 3 frames).
int32 MinHoldFrames(double seconds, double frame_rate);

/// A cue in whole centiseconds [start, end).
struct MouthCue {
  MouthShape shape;
  int64 start, end;
  bool operator==(const MouthCue &o) const {
    return shape == o.shape && start == o.start && end == o.end;
  }
};

/// Frame k's start in centiseconds: floor(100 k / frame_rate + 1e-6).
int64 FrameToCentiseconds(int64 k, double frame_rate);

/// The runs as cues (boundaries by FrameToCentiseconds; empty cues dropped
/// and equal neighbours merged).  No cues for no frames.
std::vector<MouthCue> RunsToCues(const std::vector<MouthRun> &runs,
                                 double frame_rate);

/// "%d.%02d" seconds of `cs` centiseconds (>= 0), Rhubarb's formatDuration.
std::string FormatCentiseconds(int64 cs);

/// What a Rhubarb file holds: the cues, the end in centiseconds (the
/// duration, truncated to 0.01 s), the sound file named in the metadata,
/// and the shape set (the closed mouth of an empty animation and of TSV's
/// last line is X, or A without X).
struct RhubarbAnimation {
  std::vector<MouthCue> cues;
  int64 duration = 0;
  std::string sound_file;
  MouthShapeSet shapes;
};

/// Rhubarb's tsv: "<start>\t<shape>" for each cue, then "<end>\t<X or A>".
void WriteRhubarbTsv(const RhubarbAnimation &anim, std::ostream &os);
/// Rhubarb's json (2-space indentation, one cue a line); with no cues, one
/// zero-length closed-mouth cue at 0.00 as Rhubarb writes.  Throws if
/// sound_file is not valid UTF-8.
void WriteRhubarbJson(const RhubarbAnimation &anim, std::ostream &os);
/// Rhubarb's xml (<?xml ...?>, rhubarbResult, metadata, mouthCues); no cues
/// as for json.
void WriteRhubarbXml(const RhubarbAnimation &anim, std::ostream &os);

/// A JSON string's contents as Rhubarb escapes them: \" \\ \b \f \n \r \t,
/// other code units below 0x20 or from 0x80 as \u%04x of UTF-16 (so
/// U+1F600 is \ud83d\ude00).  Throws on invalid UTF-8.
std::string EscapeRhubarbJson(const std::string &utf8);
/// Text or an attribute value as Boost.PropertyTree's write_xml escapes it:
/// & < > " ' as entities, tab and newline as &#9; and &#10;, and the first
/// space of an all-space string as &#32;.
std::string EscapeRhubarbXml(const std::string &s);

}  // namespace lipkit

#endif  // LIPKIT_BSC_BSC_MOUTH_SHAPES_H_
