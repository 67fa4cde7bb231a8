// hmm/tree-accu.h -- accumulation of decision-tree statistics from
// alignments (Kaldi's acc-tree-stats).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_HMM_TREE_ACCU_H_
#define LIPKIT_HMM_TREE_ACCU_H_

#include <string>
#include <vector>

#include "hmm/transition-model.h"
#include "matrix/matrix-common.h"
#include "tree/tree-stats.h"
#include "util/options-itf.h"

namespace lipkit {

struct AccumulateTreeStatsOptions {
  int32 context_width = 3;
  int32 central_position = 1;
  std::string ci_phones;  ///< colon-separated phone ids, e.g. "1:2:3"
  float var_floor = 0.01f;
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
  /// The sorted list of --ci-phones; throws on a malformed list.
  std::vector<int32> CiPhones() const;
};

/// The event of one frame: the phones of the window of `context_width`
/// phone instances centred (at `central_position`) on `instance` (0 beyond
/// the utterance), or only the central phone for a phone in the sorted
/// `ci_phones`; plus key -1 = `pdf_class`.
EventType MakeTreeEvent(const std::vector<int32> &phones, int32 instance,
                        int32 pdf_class, int32 context_width,
                        int32 central_position,
                        const std::vector<int32> &ci_phones);

/// Adds one utterance: `alignment` (transition ids) and `feats` (one row per
/// frame, same number of rows).  Returns false with *error set if the
/// alignment does not split into phones.
bool AccumulateTreeStats(const TransitionModel &trans_model,
                         const AccumulateTreeStatsOptions &opts,
                         const std::vector<int32> &ci_phones,
                         const std::vector<int32> &alignment,
                         const MatrixF &feats, TreeStatsAccumulator *acc,
                         std::string *error);

}  // namespace lipkit

#endif  // LIPKIT_HMM_TREE_ACCU_H_
