// tree/context-dep.h -- Kaldi's decision-tree file: an EventMap from
// (phone context, pdf class) to pdf id, inside a ContextDependency with
// context width N and central position P.
//
// Kaldi's token format, text or binary:
//   ContextDependency N P ToPdf <event-map> EndContextDependency
// where an event map is one of
//   CE <answer>                               (constant)
//   TE <key> <size> ( <map>|NULL ... )        (table on the value of key)
//   SE <key> [ yes-values ] { <yes-map> <no-map> }   (split on a set)
//   NULL
// Keys: 0..N-1 are context positions (phone at that position), -1 is the
// pdf class.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_TREE_CONTEXT_DEP_H_
#define LIPKIT_TREE_CONTEXT_DEP_H_

#include <istream>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "base/types.h"

namespace lipkit {

/// (key, value) pairs sorted by key.
typedef std::vector<std::pair<int32, int32>> EventType;
constexpr int32 kPdfClass = -1;

class EventMap {
 public:
  enum Kind { kConstant, kTable, kSplit };
  static std::unique_ptr<EventMap> Constant(int32 answer);
  static std::unique_ptr<EventMap> Table(
      int32 key, std::vector<std::unique_ptr<EventMap>> table);
  static std::unique_ptr<EventMap> Split(int32 key, std::vector<int32> yes_set,
                                         std::unique_ptr<EventMap> yes,
                                         std::unique_ptr<EventMap> no);

  /// The answer for `event`; false if the event leads to NULL or lacks a
  /// key that the map asks about.
  bool Map(const EventType &event, int32 *answer) const;
  /// Largest answer + 1 (number of pdfs).
  int32 MaxResult() const;

  /// Reads a map or NULL (returns nullptr for NULL).
  static std::unique_ptr<EventMap> Read(std::istream &is, bool binary);
  /// Writes `map` or NULL if it is null.
  static void Write(std::ostream &os, bool binary, const EventMap *map);

 private:
  Kind kind_ = kConstant;
  int32 key_ = 0;     // table and split
  int32 answer_ = 0;  // constant
  std::vector<std::unique_ptr<EventMap>> table_;  // table
  std::vector<int32> yes_set_;                     // split, sorted
  std::unique_ptr<EventMap> yes_, no_;             // split
};

class ContextDependency {
 public:
  ContextDependency() {}
  ContextDependency(int32 n, int32 p, std::unique_ptr<EventMap> to_pdf)
      : n_(n), p_(p), to_pdf_(std::move(to_pdf)) {}
  int32 ContextWidth() const { return n_; }
  int32 CentralPosition() const { return p_; }
  /// Pdf of `phone_window` (N phones, 0 for none) and pdf class; false if
  /// the tree has no answer.
  bool Compute(const std::vector<int32> &phone_window, int32 pdf_class,
               int32 *pdf_id) const;
  int32 NumPdfs() const { return to_pdf_ ? to_pdf_->MaxResult() : 0; }
  /// The map from events (keys 0..N-1 and -1) to pdf ids; null if empty.
  const EventMap *ToPdfMap() const { return to_pdf_.get(); }
  void Read(std::istream &is, bool binary);
  void Write(std::ostream &os, bool binary) const;

 private:
  int32 n_ = 1, p_ = 0;
  std::unique_ptr<EventMap> to_pdf_;
};

/// Reads a tree file (binary or text, Kaldi's header detection); throws
/// naming the file on error.
void ReadContextDependency(const std::string &rxfilename,
                           ContextDependency *ctx_dep);

/// Kaldi's monophone tree: each set of phones in `phone_sets` (a phone
/// alone or phones that share pdfs, e.g. silence variants) gets its own
/// pdfs, one per pdf class, numbered set by set in the order given.
/// `num_pdf_classes[p]` is the number of pdf classes of phone p.
ContextDependency MonophoneContextDependency(
    const std::vector<std::vector<int32>> &phone_sets,
    const std::vector<int32> &num_pdf_classes);

}  // namespace lipkit

#endif  // LIPKIT_TREE_CONTEXT_DEP_H_
