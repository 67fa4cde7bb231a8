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

}  // namespace lipkit

#endif  // LIPKIT_BSC_BSC_WEIGHT_TABLE_H_
