// bsc/bsc-weight-table.h -- text tables of named, weighted blendshape lists.
//
// The viseme table (conf/visemes_arkit.txt: each viseme's ARKit pose) and
// the retargeting map (conf/retarget_jaw_lips.txt: each rig control as a
// linear mix of ARKit shapes) share one format, one entry a line:
//   <name> [<shape>=<weight> ...]
// '#' starts a comment; blank lines are ignored; fields are separated by
// spaces or tabs.  Weights are real numbers (finite).  A name appears on one
// line only, and a shape at most once on a line.  What the names and shapes
// must be, and what a line without shapes means, is up to the reader.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BSC_BSC_WEIGHT_TABLE_H_
#define LIPKIT_BSC_BSC_WEIGHT_TABLE_H_

#include <string>
#include <utility>
#include <vector>

#include "base/types.h"
#include "bsc/bsc-names.h"

namespace lipkit {

struct WeightTableEntry {
  std::string name;
  int32 line = 0;  ///< 1-based line of the file
  std::vector<std::pair<std::string, double>> terms;  ///< in file order
};

struct WeightTable {
  std::string source;  ///< file name, for messages
  std::vector<WeightTableEntry> entries;  ///< in file order

  /// Parses the text; errors name `source`, the line and the field.
  /// `entry_what` and `term_what` name the two kinds of names in messages
  /// (e.g. "viseme" and "shape").
  static WeightTable Parse(const std::string &text, const std::string &source,
                           const std::string &entry_what,
                           const std::string &term_what);
  /// Reads an rxfilename and parses it.
  static WeightTable Read(const std::string &rxfilename,
                          const std::string &entry_what,
                          const std::string &term_what);
  /// "<source>:<line>" of an entry, for messages.
  std::string Where(const WeightTableEntry &e) const;
};

/// Where a table's ARKit shapes are among an input's columns.
struct ShapeColumns {
  std::vector<int32> column;         ///< shape k's input column, or -1
  std::vector<std::string> missing;  ///< table shapes the input lacks
  std::vector<std::string> ignored;  ///< input shapes the table does not use
  int32 num_used = 0;                ///< table shapes the input has
};

/// Matches `table_shapes` against the input's names (exact case).
ShapeColumns MatchShapeColumns(const std::vector<std::string> &table_shapes,
                               const BscNames &input);

}  // namespace lipkit

#endif  // LIPKIT_BSC_BSC_WEIGHT_TABLE_H_
