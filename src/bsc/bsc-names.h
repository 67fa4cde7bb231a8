// bsc/bsc-names.h -- blendshape names files: which name each BSC column has.
//
// A names file lists one blendshape name a line, in column order ('#' starts
// a comment, blank lines are ignored), e.g. conf/bsc_names_51.txt (ARKit's
// 52 names without tongueOut) and conf/bsc_names_speech32.txt (the 32
// speech-related shapes the regression head predicts).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BSC_BSC_NAMES_H_
#define LIPKIT_BSC_BSC_NAMES_H_

#include <map>
#include <string>
#include <vector>

#include "base/types.h"
#include "matrix/matrix-common.h"

namespace lipkit {

/// An ordered list of distinct blendshape names: name j labels column j of a
/// BSC matrix.  Lookups are exact (case-sensitive) unless they say otherwise.
class BscNames {
 public:
  BscNames() {}
  /// Throws if a name is empty, holds whitespace, ',' or '"', or repeats;
  /// `source` (a filename, or a description) is named in the messages.
  explicit BscNames(const std::vector<std::string> &names,
                    const std::string &source = "name list");

  /// Reads a names file (an rxfilename); errors name the file and line.
  static BscNames Read(const std::string &rxfilename);
  /// Parses the text of a names file; `source` is used in messages.
  static BscNames Parse(const std::string &text, const std::string &source);

  int32 Dim() const { return static_cast<int32>(names_.size()); }
  const std::string &Name(int32 j) const { return names_.at(j); }
  const std::vector<std::string> &Names() const { return names_; }
  /// Where the names came from (for messages).
  const std::string &Source() const { return source_; }

  /// Column of `name`, or -1 when absent.
  int32 Index(const std::string &name) const;
  /// Column of `name` compared without regard to case (Live Link Face
  /// writes "JawOpen" for ARKit's "jawOpen"), or -1.
  int32 IndexIgnoreCase(const std::string &name) const;
  /// Column of `name`; throws "unknown blendshape name" naming `what`
  /// (e.g. "--extra-scale-names") and this list's source.
  int32 IndexOrError(const std::string &name, const std::string &what) const;
  /// Columns of each of `names` (in that order); throws on an unknown or a
  /// repeated name.
  std::vector<int32> Indices(const std::vector<std::string> &names,
                             const std::string &what) const;

  bool operator==(const BscNames &other) const {
    return names_ == other.names_;
  }

 private:
  std::vector<std::string> names_;
  std::map<std::string, int32> index_;
  std::map<std::string, int32> index_lower_;
  std::string source_;
};

/// For each name of `to`, its column in `from`, or -1 when `from` lacks it
/// (e.g. 32 predicted speech shapes into the 51 columns of a face model).
std::vector<int32> ColumnMap(const BscNames &from, const BscNames &to);

/// Rearranges columns by a ColumnMap: out column j is in.col(map[j]), or
/// `fill` where map[j] is -1.
void MapColumns(const MatrixF &in, const std::vector<int32> &map, float fill, MatrixF *out);

/// Splits "a,b,c" (spaces around commas allowed) into names; "" gives none.
std::vector<std::string> SplitNameList(const std::string &list);

/// Lower-cases ASCII letters.
std::string AsciiLower(const std::string &s);

}  // namespace lipkit

#endif  // LIPKIT_BSC_BSC_NAMES_H_
