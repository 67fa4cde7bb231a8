// hmm/transition-model.h -- Kaldi's TransitionModel: transition ids and
// their probabilities.
//
// Numbering follows Kaldi so that ali-to-pdf and ali-to-phones mean the
// same thing on lipkit and Kaldi alignments:
//  - a tuple is (phone, hmm-state, pdf); the tuples are sorted, and
//    transition-state s (1-based) is the s-th tuple;
//  - each transition-state has one transition-id per transition of its
//    hmm-state in the topology, in topology order; transition-ids are
//    1-based and consecutive over transition-states (0 is reserved, as for
//    epsilon in Kaldi's graphs);
//  - log-probabilities are kept per transition-id (index 0 unused).
// Pdfs come from a ContextDependency; for the monophone stage each
// (phone, pdf-class) has its own pdf (or one shared by a set of phones).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_HMM_TRANSITION_MODEL_H_
#define LIPKIT_HMM_TRANSITION_MODEL_H_

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "base/types.h"
#include "hmm/hmm-topology.h"
#include "matrix/matrix-common.h"
#include "tree/context-dep.h"
#include "util/options-itf.h"

namespace lipkit {

struct MleTransitionUpdateConfig {
  float floor = 0.01f;      ///< probability floor
  float mincount = 5.0f;    ///< transition-states with fewer counts keep old probs
  void Register(OptionsItf *opts);
};

class TransitionModel {
 public:
  struct Tuple {
    int32 phone, hmm_state, pdf;
    bool operator<(const Tuple &o) const {
      if (phone != o.phone) return phone < o.phone;
      if (hmm_state != o.hmm_state) return hmm_state < o.hmm_state;
      return pdf < o.pdf;
    }
    bool operator==(const Tuple &o) const {
      return phone == o.phone && hmm_state == o.hmm_state && pdf == o.pdf;
    }
  };

  TransitionModel() {}
  /// Builds the model for a tree of context width 1 to 3: one tuple per
  /// (phone, emitting hmm-state, pdf) for every pdf the tree gives that
  /// state in some context; probabilities from the topology.
  TransitionModel(const ContextDependency &ctx_dep, const HmmTopology &topo);
  /// Builds from explicit tuples (any order, duplicates removed).
  TransitionModel(const HmmTopology &topo, std::vector<Tuple> tuples);

  void Read(std::istream &is, bool binary);
  void Write(std::ostream &os, bool binary) const;

  const HmmTopology &GetTopo() const { return topo_; }
  const std::vector<int32> &GetPhones() const { return topo_.GetPhones(); }
  int32 NumTransitionIds() const { return static_cast<int32>(id2state_.size()) - 1; }
  int32 NumTransitionStates() const { return static_cast<int32>(tuples_.size()); }
  int32 NumPdfs() const { return num_pdfs_; }

  bool IsTransitionId(int32 tid) const { return tid >= 1 && tid <= NumTransitionIds(); }
  /// Transition-state (1-based) of (phone, hmm_state, pdf); -1 if none.
  int32 TupleToTransitionState(int32 phone, int32 hmm_state, int32 pdf) const;
  /// Transition-id of transition index `trans_index` of transition-state `ts`.
  int32 PairToTransitionId(int32 ts, int32 trans_index) const;
  int32 TransitionIdToTransitionState(int32 tid) const { return id2state_[tid]; }
  int32 TransitionIdToTransitionIndex(int32 tid) const;
  int32 TransitionIdToPdf(int32 tid) const { return tuples_[id2state_[tid] - 1].pdf; }
  int32 TransitionIdToPhone(int32 tid) const { return tuples_[id2state_[tid] - 1].phone; }
  int32 TransitionIdToHmmState(int32 tid) const { return tuples_[id2state_[tid] - 1].hmm_state; }
  const Tuple &TransitionStateToTuple(int32 ts) const { return tuples_[ts - 1]; }
  int32 NumTransitionIndices(int32 ts) const;
  /// Destination hmm-state of the transition.
  int32 TransitionIdToDestState(int32 tid) const;
  bool IsSelfLoop(int32 tid) const;
  /// True if the transition enters the phone's final state (ends the phone).
  bool IsFinal(int32 tid) const;
  /// The self-loop transition-id of `ts`, or 0 if it has none.
  int32 SelfLoopOf(int32 ts) const;

  float GetTransitionLogProb(int32 tid) const { return log_probs_[tid]; }
  /// log P(self-loop) of ts; -inf if it has none.
  float GetSelfLoopLogProb(int32 ts) const;
  /// log P(tid | not a self-loop), which the graphs use with
  /// --self-loop-scale as Kaldi does.
  float GetTransitionLogProbIgnoringSelfLoops(int32 tid) const;

  /// Maximum-likelihood update from counts indexed by transition-id.
  /// Returns the objective improvement; *count is the total count.
  void MleUpdate(const VectorD &stats, const MleTransitionUpdateConfig &cfg,
                 double *objf_impr, double *count);

  bool Compatible(const TransitionModel &other) const {
    return topo_ == other.topo_ && tuples_ == other.tuples_;
  }

 private:
  void ComputeDerived();
  void InitProbsFromTopo();

  HmmTopology topo_;
  std::vector<Tuple> tuples_;
  std::vector<int32> state2id_;  // ts -> first tid; size num_ts + 2
  std::vector<int32> id2state_;  // tid -> ts; index 0 unused
  VectorF log_probs_;            // indexed by tid; [0] unused
  int32 num_pdfs_ = 0;
};

/// Which pdfs model silence: flags, one per pdf, true where every
/// transition-state using the pdf belongs to one of `silence_phones` (with a
/// tree whose silence phones have their own roots, as Kaldi's recipes build
/// it, each silence pdf is used by silence phones only).  *num_shared gets
/// the number of pdfs used by silence and non-silence phones alike (flagged
/// false) if not null.  Throws if a silence phone is not in the topology.
std::vector<bool> SilencePdfs(const TransitionModel &trans_model,
                              const std::vector<int32> &silence_phones,
                              int32 *num_shared = nullptr);

/// Splits an alignment into phone instances: each run ends at a transition
/// into the phone's final state.  Returns false (leaving a partial result)
/// if the alignment is not a sequence of whole phones.
bool SplitToPhones(const TransitionModel &trans_model,
                   const std::vector<int32> &alignment,
                   std::vector<std::vector<int32>> *split);

}  // namespace lipkit

#endif  // LIPKIT_HMM_TRANSITION_MODEL_H_
