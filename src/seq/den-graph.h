// seq/den-graph.h -- the denominator graph of lattice-free sequence
// training: an HMM over pdfs made of the phone n-gram and the phones' HMMs.
//
// Nodes are emitting HMM-state instances, each with a pdf.  One copy of a
// phone's HMM exists per (phone, n-gram state reached after it); leaving a
// copy of phone p in n-gram state h enters the copy of q for state
// NextState(h, q) with probability P(exit) P(q | h), or ends the utterance
// with P(exit) P(</s> | h).  A path of T frames visits T nodes; its
// probability is initial(first) * prod arcs * final(last).  Probabilities
// are kept as such (not logs) because the forward-backward runs in scaled
// arithmetic.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_SEQ_DEN_GRAPH_H_
#define LIPKIT_SEQ_DEN_GRAPH_H_

#include <string>
#include <vector>

#include "base/types.h"
#include "hmm/transition-model.h"
#include "seq/phone-lm.h"
#include "util/options-itf.h"

namespace lipkit {

struct DenGraph {
  /// Pdf of each node, in [0, num_pdfs).
  std::vector<int32> node_pdf;
  /// Phone of each node (for reports and silence handling).
  std::vector<int32> node_phone;
  /// Arcs sorted by source: arcs of node i are [arc_begin[i], arc_begin[i+1]).
  std::vector<int32> arc_begin;
  std::vector<int32> arc_dest;
  std::vector<double> arc_prob;
  /// Probability of starting in / ending after each node.
  std::vector<double> initial, final_prob;
  int32 num_pdfs = 0;

  int32 NumNodes() const { return static_cast<int32>(node_pdf.size()); }
  int32 NumArcs() const { return static_cast<int32>(arc_dest.size()); }
  /// Builds the arrays from unsorted (src, dest, prob) triples.
  void SetArcs(const std::vector<int32> &src, const std::vector<int32> &dest,
               const std::vector<double> &prob);
  /// Throws unless the arrays are consistent (sizes, pdf ranges, finite
  /// non-negative probabilities).
  void Check() const;
};

struct DenGraphOptions {
  /// Scale on the HMM transition log-probabilities (1: as estimated).
  double transition_scale = 1.0;
  /// Scale on each state's expected duration 1 / (1 - self-loop), at least
  /// one frame (for features at another frame rate than the HMMs').
  double duration_scale = 1.0;
  /// Share of each arc between states moved to skip the destination state.
  double skip_prob = 0.0;
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// Maps every phone to the smallest phone id whose HMM has the same pdf per
/// state and the same arcs (word-position variants of a phone in a
/// monophone model, e.g. SIL_B and SIL_E): such phones give the same paths
/// over pdfs, so the n-gram can treat them as one token and the graph stays
/// small (the representative's transition probabilities are used).  (*phone_map)[p] for p up to the largest phone; 0 for ids
/// that are not phones.
void PdfEquivalentPhoneMap(const TransitionModel &trans_model,
                           std::vector<int32> *phone_map);

/// Builds the graph of `lm` with the HMMs of `trans_model`.  Each
/// (phone, HMM state) must have a single pdf (context-independent models,
/// as the monophone stage gives); throws otherwise or if a phone of the LM
/// has no topology.
void BuildDenGraph(const TransitionModel &trans_model, const PhoneLm &lm,
                   const DenGraphOptions &opts, DenGraph *graph);

}  // namespace lipkit

#endif  // LIPKIT_SEQ_DEN_GRAPH_H_
