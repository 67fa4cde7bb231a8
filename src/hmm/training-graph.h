// hmm/training-graph.h -- per-utterance alignment graphs built from a
// transcript, a lexicon and the transition model, without FSTs.
//
// A graph's nodes are emitting HMM-state instances.  Every arc carries a
// transition-id and a log weight (graph weight: lexicon, optional silence
// and scaled transition log-probabilities) and leads to another node or to
// the end of the utterance.  Following Kaldi, frame t is emitted by the
// node the path is in at frame t, and the alignment records the
// transition-id of the arc taken out of it, so ali-to-pdf of frame t is
// the pdf of that node.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_HMM_TRAINING_GRAPH_H_
#define LIPKIT_HMM_TRAINING_GRAPH_H_

#include <istream>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "base/types.h"
#include "hmm/transition-model.h"
#include "tree/context-dep.h"
#include "util/options-itf.h"

namespace lipkit {

/// Pronunciations by word id, read from Kaldi's lang/phones/align_lexicon.int
/// ("<word-id> <word-id> <phone-id> ...", one pronunciation a line; entries
/// for word 0, Kaldi's <eps> silence entry, are ignored).
class Lexicon {
 public:
  void Read(const std::string &rxfilename);
  void AddPronunciation(int32 word, const std::vector<int32> &phones);
  /// Null if the word has no pronunciation.
  const std::vector<std::vector<int32>> *Pronunciations(int32 word) const;
  size_t NumWords() const { return prons_.size(); }

 private:
  std::map<int32, std::vector<std::vector<int32>>> prons_;
};

struct TrainingGraphOptions {
  float transition_scale = 1.0f;  ///< scale on non-self-loop log-probs
  float self_loop_scale = 1.0f;   ///< scale on self-loop log-probs
  int32 optional_silence = 0;     ///< phone id; 0 means no optional silence
  float sil_prob = 0.5f;          ///< probability of silence between words
  void Register(OptionsItf *opts);
  void Validate() const;
};

struct AlignGraph {
  static constexpr int32 kFinal = -1;
  struct Arc {
    int32 dest;    ///< node, or kFinal
    int32 tid;     ///< transition-id (the frame's label)
    float weight;  ///< log weight
  };
  /// Column of each node's pdf in `pdfs` (the likelihood matrix columns).
  std::vector<int32> node_col;
  /// Distinct pdfs used, in column order.
  std::vector<int32> pdfs;
  /// Outgoing arcs per node.
  std::vector<std::vector<Arc>> arcs;
  /// Entry nodes with their log weights (no frame consumed).
  std::vector<std::pair<int32, float>> start;
  int32 NumNodes() const { return static_cast<int32>(arcs.size()); }
  /// Fewest frames of any complete path (0 if the graph has none).
  int32 MinFrames() const;
  /// Adds a node for pdf `pdf`, returning its index.
  int32 AddNode(int32 pdf);
};

/// The transition-state of an HMM state in its phone context: the pdf is
/// ctx_dep.Compute(window, pdf_class) with the window (left, phone, right)
/// cut to the tree's context (0 = no phone, at the utterance edges).
/// Without a tree (null), the model itself must give each (phone,
/// hmm-state) one pdf, as a monophone model does.  Trees with more than
/// one phone of context on either side are rejected (LK_ERR).
class ContextStateLookup {
 public:
  ContextStateLookup(const TransitionModel &trans_model,
                     const ContextDependency *ctx_dep);
  /// Phones of context used on each side (0 or 1).
  int32 LeftContext() const { return left_; }
  int32 RightContext() const { return right_; }
  /// -1 with *error set if the tree has no answer or the model no such
  /// transition-state.
  int32 Get(int32 left, int32 phone, int32 hmm_state, int32 right,
            std::string *error) const;
  const TransitionModel &Model() const { return tm_; }

 private:
  const TransitionModel &tm_;
  const ContextDependency *ctx_dep_;
  int32 left_ = 0, right_ = 0;
  mutable std::map<std::pair<int32, int32>, int32> mono_cache_;
};

/// The log weight a graph arc with transition-id `tid` takes from the
/// transition model: self_loop_scale * log p(self-loop) for self-loops,
/// else transition_scale * log p(tid | not a self-loop) + self_loop_scale
/// * log(1 - p(self-loop)), as Kaldi's graphs weight them.
float TransitionWeight(const TransitionModel &trans_model,
                       float transition_scale, float self_loop_scale,
                       int32 tid);

/// Adds TransitionWeight() to every arc: graphs compiled with zero scales
/// (compile-train-graphs) get the current model's transition
/// probabilities at alignment time, as Kaldi's gmm-align-compiled does.
void AddTransitionWeights(const TransitionModel &trans_model,
                          float transition_scale, float self_loop_scale,
                          AlignGraph *graph);

/// Checks that a graph (e.g. read from an archive) fits a model: node
/// columns and arc destinations in range, every label a transition-id of
/// trans_model whose pdf is the node's, pdfs below num_pdfs.  False with
/// *error naming the first problem.
bool CheckAlignGraph(const AlignGraph &graph, const TransitionModel &trans_model,
                     int32 num_pdfs, std::string *error);

/// An AlignGraph as a table object (lipkit's own format, Kaldi token
/// style; there is no FST):
///   <AlignGraph> <Pdfs> [ pdfs ] <NodeCols> [ cols ] <Start> K (node w)*K
///   <Arcs> N then per node: M (dest tid weight)*M  </AlignGraph>
/// Weights are floats: binary archives keep them exactly, text ones to
/// 7 significant digits.
void WriteAlignGraph(std::ostream &os, bool binary, const AlignGraph &graph);
/// Throws on malformed input (sizes, indices out of range).
void ReadAlignGraph(std::istream &is, bool binary, AlignGraph *graph);

class AlignGraphHolder {
 public:
  typedef AlignGraph T;
  static void Write(std::ostream &os, bool binary, const T &t);
  void Read(std::istream &is);
  const T &Value() const { return t_; }
  T &Value() { return t_; }
  static bool ExtractRange(const T &, const std::string &range, T *);

 private:
  T t_;
};

/// Builds the graph of `words` (word ids): each word by any of its
/// pronunciations, optional silence (with probability sil_prob) before the
/// first word, between words and after the last.  Each HMM state takes the
/// pdf that `ctx_dep` gives it in its context along the path (the
/// neighbouring phones, the optional silence when taken, 0 at the ends):
/// a phone-level graph is built first, then each phone arc is expanded
/// into one copy per set of contexts with the same pdfs (left phones x
/// right phones), linked only to the copies of its neighbours that agree
/// with it.  With a monophone tree every phone has one copy.  `ctx_dep`
/// may be null for a monophone model.  Returns false with *error set if a
/// word has no pronunciation, a phone no topology, or the tree no pdf.
bool BuildTrainingGraph(const TransitionModel &trans_model,
                        const ContextDependency *ctx_dep,
                        const Lexicon &lexicon,
                        const std::vector<int32> &words,
                        const TrainingGraphOptions &opts, AlignGraph *graph,
                        std::string *error);
/// The same for a monophone model (no tree).
bool BuildTrainingGraph(const TransitionModel &trans_model,
                        const Lexicon &lexicon,
                        const std::vector<int32> &words,
                        const TrainingGraphOptions &opts, AlignGraph *graph,
                        std::string *error);

/// Builds the graph of a phone sequence with no alternatives (for tests and
/// for equal alignment); throws on error.
void BuildLinearPhoneGraph(const TransitionModel &trans_model,
                           const ContextDependency *ctx_dep,
                           const std::vector<int32> &phones,
                           const TrainingGraphOptions &opts,
                           AlignGraph *graph);
void BuildLinearPhoneGraph(const TransitionModel &trans_model,
                           const std::vector<int32> &phones,
                           const TrainingGraphOptions &opts,
                           AlignGraph *graph);

/// Kaldi's align-equal, made deterministic: the phones of the first
/// pronunciation of each word, with `silence_phone` (if > 0) at the start
/// and the end when there are frames enough for them; each phone through
/// its states 0, 1, ..., n-1 when the topology allows it (else its shortest
/// path), frames shared as equally as possible between the states.  False
/// with *error set if a word is unknown or there are fewer frames than
/// states.  Pdfs come from `ctx_dep` in each phone's context (null: a
/// monophone model).
bool EqualAlign(const TransitionModel &trans_model,
                const ContextDependency *ctx_dep, const Lexicon &lexicon,
                const std::vector<int32> &words, int32 num_frames,
                int32 silence_phone, std::vector<int32> *alignment,
                std::string *error);
bool EqualAlign(const TransitionModel &trans_model, const Lexicon &lexicon,
                const std::vector<int32> &words, int32 num_frames,
                int32 silence_phone, std::vector<int32> *alignment,
                std::string *error);

}  // namespace lipkit

#endif  // LIPKIT_HMM_TRAINING_GRAPH_H_
