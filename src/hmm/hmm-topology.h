// hmm/hmm-topology.h -- HMM topologies per phone, in Kaldi's "topo" format.
//
// Text form (as in a Kaldi lang directory's topo file):
//   <Topology>
//   <TopologyEntry>
//   <ForPhones> 1 2 3 </ForPhones>
//   <State> 0 <PdfClass> 0 <Transition> 0 0.75 <Transition> 1 0.25 </State>
//   ...
//   <State> 3 </State>
//   </TopologyEntry>
//   </Topology>
// State 0 is the entry state; the last state is the final (non-emitting)
// state and has no transitions.  Every other state must be emitting.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_HMM_HMM_TOPOLOGY_H_
#define LIPKIT_HMM_HMM_TOPOLOGY_H_

#include <istream>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "base/types.h"

namespace lipkit {

class HmmTopology {
 public:
  struct HmmState {
    /// Pdf class of the state; -1 for the final (non-emitting) state.
    int32 pdf_class = -1;
    /// (destination state, probability) pairs.
    std::vector<std::pair<int32, float>> transitions;
  };
  /// The states of one phone's HMM; the last one is final.
  typedef std::vector<HmmState> TopologyEntry;

  HmmTopology() {}

  /// Reads Kaldi's text or binary form (after the caller has consumed the
  /// "\0B" header, which sets `binary`).  Throws on malformed input.
  void Read(std::istream &is, bool binary);
  void Write(std::ostream &os, bool binary) const;

  /// Checks the invariants listed in the file comment; throws if violated.
  void Check() const;

  /// The entry for `phone`; throws if the phone has no topology.
  const TopologyEntry &TopologyForPhone(int32 phone) const;
  /// Number of distinct pdf classes of `phone` (max pdf_class + 1).
  int32 NumPdfClasses(int32 phone) const;
  /// Sorted list of phones that have a topology.
  const std::vector<int32> &GetPhones() const { return phones_; }
  /// Fewest emitting states on any path from entry to final of `phone`
  /// (the fewest frames the phone can take).
  int32 MinLength(int32 phone) const;
  bool IsPhone(int32 phone) const {
    return phone > 0 && phone < static_cast<int32>(phone2idx_.size()) &&
           phone2idx_[phone] >= 0;
  }

  /// Builds a topology from entries and the phones of each entry.
  void Init(const std::vector<std::vector<int32>> &phones_per_entry,
            const std::vector<TopologyEntry> &entries);

  bool operator==(const HmmTopology &other) const;

 private:
  static int32 MinLengthOfEntry(const TopologyEntry &entry);
  std::vector<int32> phones_;     // sorted phones that have a topology
  std::vector<int32> phone2idx_;  // phone -> entry index, -1 if none
  std::vector<TopologyEntry> entries_;
};

/// Kaldi's standard topology: 3-state left-to-right for `phones`
/// (self-loop 0.75, forward 0.25) and a 5-state ergodic-middle silence
/// model for `silence_phones`, as utils/gen_topo.pl writes them.
HmmTopology MakeStandardTopology(const std::vector<int32> &phones,
                                 const std::vector<int32> &silence_phones);

}  // namespace lipkit

#endif  // LIPKIT_HMM_HMM_TOPOLOGY_H_
