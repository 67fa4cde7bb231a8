// bsc/bsc-retarget.h -- BSCs to another rig's controls by a linear map.
//
// A retargeting map (e.g. conf/retarget_jaw_lips.txt) has one line per
// control of the target rig, in the format of bsc/bsc-weight-table.h:
//   <target> <source>=<weight> <source>=<weight> ...
// The target's value in a frame is the weighted sum of the named source
// columns (weights are any finite reals: negative ones subtract); sources
// a line does not name do not contribute.  A line with no sources is the
// identity: the target copies the source column of the same name (which
// must exist).  Output columns are the targets in the file's order; source
// names must be among the input's names (exact case).  The sums are then
// clamped to [clamp_min, clamp_max] unless clamping is off.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BSC_BSC_RETARGET_H_
#define LIPKIT_BSC_BSC_RETARGET_H_

#include <string>

#include "base/types.h"
#include "bsc/bsc-names.h"
#include "bsc/bsc-weight-table.h"
#include "matrix/matrix-common.h"
#include "util/options-itf.h"

namespace lipkit {

struct RetargetOptions {
  bool clamp = true;
  float clamp_min = 0.0f;
  float clamp_max = 1.0f;
  /// Registers --clamp, --clamp-min, --clamp-max.
  void Register(OptionsItf *opts);
  /// Throws unless the bounds are finite and clamp_min < clamp_max.
  void Validate() const;
};

class RetargetMap {
 public:
  /// Reads an rxfilename; errors name the file and line.
  static RetargetMap Read(const std::string &rxfilename);
  /// Parses the text of a map; `source` is used in messages.  Throws on the
  /// format errors of WeightTable::Parse and on an invalid target name.
  static RetargetMap Parse(const std::string &text, const std::string &source);

  /// The output columns' names, in file order.
  const BscNames &TargetNames() const { return targets_; }
  int32 NumTargets() const { return targets_.Dim(); }
  /// Number of identity lines (targets without sources).
  int32 NumIdentity() const;
  const std::string &Source() const { return table_.source; }

  /// The map as a NumTargets() x sources.Dim() matrix for input columns
  /// named by `sources`.  Throws, naming the map's line, the name and the
  /// names file (sources.Source()), on a source name that is not there (or
  /// an identity target that is not a source name).
  MatrixD Matrix(const BscNames &sources) const;

 private:
  WeightTable table_;
  BscNames targets_;
};

/// out = in * map^T, clamped as opts say; *out is in.rows() x map.rows().
/// Throws on a column count other than map.cols() and, naming the frame
/// (0-based) and the column's name in `names`, on a value that is not
/// finite.  Adds the number of values clamped to *num_clamped when given.
void Retarget(const MatrixD &map, const RetargetOptions &opts,
              const BscNames &names, const MatrixF &in, MatrixF *out,
              int64 *num_clamped = nullptr);

}  // namespace lipkit

#endif  // LIPKIT_BSC_BSC_RETARGET_H_
