// bsc/bsc-formats.h -- BSC curves in the formats animation tools read:
// Live Link Face CSV (read and write), plain CSV and JSON (write).
//
// Live Link Face CSV (the layout the iPhone app exports, which Unreal's
// Live Link Face importer and the Blender and Maya importers read):
//   Timecode,BlendShapeCount,EyeBlinkLeft,...,TongueOut,HeadYaw,HeadPitch,
//   HeadRoll,LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,
//   RightEyeRoll
//   00:00:00:00.000,61,0.0123,...
// BlendShapeCount is the number of value columns that follow (61: ARKit's
// 52 shapes in the app's order, which swaps jawLeft/jawRight and
// mouthLeft/mouthRight relative to ARKit's documentation, then 9 head and
// eye rotations).  Names are ARKit's with a capital first letter and match
// a names file without regard to case.  Timecode is HH:MM:SS:FF.fff: FF is
// the frame number within the second counted at the timecode rate, and
// .fff its fraction (sub-frame) in thousandths of a frame.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BSC_BSC_FORMATS_H_
#define LIPKIT_BSC_BSC_FORMATS_H_

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "base/types.h"
#include "bsc/bsc-names.h"
#include "matrix/matrix-common.h"

namespace lipkit {

/// The 61 value columns of a Live Link Face CSV, in the app's order.
const std::vector<std::string> &LiveLinkFaceColumns();
/// Number of those that are blendshapes (52; the rest are rotations).
constexpr int32 kLiveLinkNumBlendshapes = 52;

/// Formats a time in seconds as a Live Link Face timecode, frames counted
/// at `timecode_rate` (e.g. 60): 1.5 s at 60 -> "00:00:01:30.000".
std::string FormatLiveLinkTimecode(double seconds, double timecode_rate);
/// Parses "HH:MM:SS:FF" or "HH:MM:SS:FF.fff" into seconds; false (with the
/// reason in *why) when malformed or when FF is not below timecode_rate.
bool ParseLiveLinkTimecode(const std::string &timecode, double timecode_rate,
                           double *seconds, std::string *why);

/// One take read from a Live Link Face CSV.
struct LiveLinkTake {
  std::vector<std::string> columns;  ///< value columns, as in the header
  std::vector<double> times;         ///< seconds, strictly increasing
  MatrixF values;                    ///< one row per line, one column each
  /// Times of the lines where the app lost tracking: it writes only
  /// '<timecode>,0' there.  Those lines are not in times/values.
  std::vector<double> lost_times;
};

/// How lost-tracking lines are filled (LiveLinkTake::lost_times): linear
/// interpolation across the gap, or the last tracked values held.  Before
/// the first and after the last tracked line the nearest tracked values are
/// held either way, so the take keeps its length.
enum class LostRowFill { kInterpolate, kHold };

/// Adds, at each lost time, a row that makes ResampleLinear() fill the gap
/// as `fill` says (kInterpolate adds rows only at the ends; kHold adds a copy
/// of the last tracked row at every lost time), and clears lost_times.
void FillLostLiveLinkRows(LostRowFill fill, LiveLinkTake *take);

/// Reads a Live Link Face CSV.  Errors name `source` and the line: a header
/// not starting with Timecode,BlendShapeCount; a column name that is no
/// Live Link Face column (unknown name) or repeats; a line with the wrong
/// number of fields or a BlendShapeCount that disagrees with the header;
/// a bad, non-increasing timecode; a value that is not a finite number; a
/// take whose every line lost tracking.  A line '<timecode>,0' (tracking
/// lost) goes to lost_times.
void ReadLiveLinkCsv(std::istream &is, const std::string &source,
                     double timecode_rate, LiveLinkTake *take);

/// Linear interpolation of samples at `times` (strictly increasing) at
/// times[0] + k / frame_rate for k = 0 .. floor((times.back() - times[0])
/// * frame_rate), one output row each.  A frame time within 1 us of a
/// sample time takes that sample unchanged.
void ResampleLinear(const std::vector<double> &times, const MatrixF &values,
                    double frame_rate, MatrixF *out);

/// The columns of `take` named by `names` (case-insensitive), resampled to
/// `frame_rate`.  Throws when a name has no column in the take.
void LiveLinkTakeToBsc(const LiveLinkTake &take, const BscNames &names,
                       double frame_rate, const std::string &source,
                       MatrixF *bsc);

/// Writes a Live Link Face CSV: frame t at start_seconds + t / frame_rate;
/// shapes missing from `names` and the rotations are written as 0.  Throws
/// when a name is not a Live Link Face blendshape (it would be lost).
void WriteLiveLinkCsv(const MatrixF &bsc, const BscNames &names,
                      double frame_rate, double timecode_rate,
                      double start_seconds, std::ostream &os);

/// The same file written a frame at a time (live output): Header() once,
/// then Row() for frames 0, 1, ... as they come.
class LiveLinkCsvStream {
 public:
  /// Throws as WriteLiveLinkCsv() does for names that would be lost.
  LiveLinkCsvStream(const BscNames &names, double frame_rate,
                    double timecode_rate, double start_seconds);
  void Header(std::ostream &os) const;
  /// Frame t: names.Dim() values.
  void Row(int64 t, const float *values, std::ostream &os) const;

 private:
  std::vector<int32> src_;  // per Live Link column: the names index or -1
  double frame_rate_, timecode_rate_, start_seconds_;
};

/// Plain CSV: a header "frame,time,<names>", then one line per frame with
/// the frame index, its time in seconds and the values.
void WriteBscCsv(const MatrixF &bsc, const BscNames &names, double frame_rate,
                 std::ostream &os);

/// JSON: {"key", "frame_rate", "num_frames", "duration", "names", "frames":
/// [[...], ...]} on one line, values with the shortest decimal form that
/// reads back to the same float.
void WriteBscJson(const std::string &key, const MatrixF &bsc,
                  const BscNames &names, double frame_rate, std::ostream &os);

/// Shortest fixed-notation decimal text that reads back to exactly `v`.
std::string FloatToShortestString(float v);

}  // namespace lipkit

#endif  // LIPKIT_BSC_BSC_FORMATS_H_
