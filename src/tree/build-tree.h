// tree/build-tree.h -- Kaldi's decision-tree state tying: questions per
// key, the roots file, greedy top-down splitting with one diagonal
// Gaussian per leaf, bottom-up merging of leaves within each root, and the
// automatic generation of phone questions by top-down clustering.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_TREE_BUILD_TREE_H_
#define LIPKIT_TREE_BUILD_TREE_H_

#include <istream>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "tree/context-dep.h"
#include "tree/tree-stats.h"
#include "util/options-itf.h"

namespace lipkit {

/// The questions (sets of values, each sorted) that may be asked of each
/// key: phone sets for context positions 0..N-1, pdf-class sets for -1.
class Questions {
 public:
  void SetQuestionsOf(int32 key, const std::vector<std::vector<int32>> &qs);
  bool HasQuestions(int32 key) const { return q_.count(key) != 0; }
  const std::vector<std::vector<int32>> &QuestionsOf(int32 key) const;
  std::vector<int32> Keys() const;
  /// Token format: <Questions> <NumKeys> K { <Key> k <NumQuestions> n
  /// [int vector]* } </Questions>
  void Write(std::ostream &os, bool binary) const;
  void Read(std::istream &is, bool binary);

 private:
  std::map<int32, std::vector<std::vector<int32>>> q_;
};

/// Kaldi's compile-questions: the phone questions (sorted, duplicates
/// removed) for keys 0..N-1 and {0}, {0,1}, ..., {0..max-2} for the pdf
/// class, where max is the largest number of pdf classes of any phone.
Questions CompileQuestions(const std::vector<std::vector<int32>> &phone_questions,
                           int32 context_width, int32 max_num_pdf_classes);

/// One line of roots.int: "shared|not-shared split|not-split phone...".
struct TreeRoot {
  bool shared = true;
  bool split = true;
  std::vector<int32> phones;  ///< sorted
};
/// Reads a roots file; errors name the file and the line.
void ReadRootsFile(const std::string &rxfilename, std::vector<TreeRoot> *roots);

struct BuildTreeOptions {
  int32 max_leaves = 2000;     ///< stop splitting at this many leaves (0: no limit)
  double thresh = 300.0;       ///< minimum log-likelihood gain of a split
  double cluster_thresh = -1;  ///< merge leaves of a root whose merge costs less;
                               ///< -1: the smallest split made; 0: no merging
  double min_count = 0.0;      ///< a split must leave at least this count on each side
  int32 central_position = 1;
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// What BuildTree did, for the logs.
struct BuildTreeSummary {
  int32 num_stub_leaves = 0, num_leaves_split = 0, num_leaves = 0;
  double split_gain = 0.0;     ///< total log-likelihood gain of the splits
  double cluster_change = 0.0; ///< objf change of the merging (<= 0)
  double smallest_split = 0.0;
  double total_count = 0.0;
  /// Per root: phones, leaves after merging, count, gain of its splits.
  struct Root {
    std::vector<int32> phones;
    int32 num_leaves = 0;
    double count = 0.0, gain = 0.0;
  };
  std::vector<Root> roots;
};

/// Kaldi's BuildTree.  `num_pdf_classes[p]` is the number of pdf classes of
/// phone p (0 for phones without a topology, which roots may not name).
/// Every event of `stats` must map to a root (throws naming the event).
/// Returns the tree's event map, leaves numbered 0..L-1 depth-first.
std::unique_ptr<EventMap> BuildTree(const Questions &questions,
                                    const std::vector<TreeRoot> &roots,
                                    const std::vector<int32> &num_pdf_classes,
                                    const BuildTreeStats &stats,
                                    const BuildTreeOptions &opts,
                                    BuildTreeSummary *summary);

/// Kaldi's AutomaticallyObtainQuestions (cluster-phones): pools the stats
/// of the pdf classes in `pdf_classes` per phone set, clusters the sets top
/// down by binary likelihood-based k-means until every cluster is one set,
/// and returns every cluster formed (its phones, sorted) plus the input sets,
/// sorted and unique.  Deterministic (fixed seed).
void AutomaticallyObtainQuestions(const BuildTreeStats &stats,
                                  const std::vector<std::vector<int32>> &phone_sets,
                                  const std::vector<int32> &pdf_classes,
                                  int32 central_position,
                                  std::vector<std::vector<int32>> *questions);

/// Two-way k-means of `points` maximising the summed objf; `num_tries`
/// random starts (seeded by `seed`).  Returns the objf gain over one
/// cluster; *assignment gets 0 or 1 per point (both used if gain > 0).
double TwoWayKMeans(const std::vector<GaussStats> &points, int32 num_tries,
                    uint32 seed, std::vector<int32> *assignment);

/// Reads Kaldi's integer sets file (one set per line, e.g. sets.int or
/// questions.int); errors name the file and line.  Empty lines are skipped.
void ReadIntegerSets(const std::string &rxfilename,
                     std::vector<std::vector<int32>> *sets);
/// Writes sets one per line, space-separated (Kaldi's questions.int).
void WriteIntegerSets(const std::string &wxfilename,
                      const std::vector<std::vector<int32>> &sets);

}  // namespace lipkit

#endif  // LIPKIT_TREE_BUILD_TREE_H_
