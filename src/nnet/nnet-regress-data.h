// nnet/nnet-regress-data.h -- the regressor's data: which target columns are
// learned, per-utterance checks, the targets' median (the head's initial
// bias), the cache of the frozen part's outputs, and the training and
// held-out sets built on it.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_REGRESS_DATA_H_
#define LIPKIT_NNET_NNET_REGRESS_DATA_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nnet/nnet-nnet.h"
#include "nnet/nnet-train.h"
#include "util/options-itf.h"

namespace lipkit {

// ---------------------------------------------------------- the target data

/// Which columns of the target matrices are learned.  `spec` is empty (all
/// columns), a file of names (one per line, '#' comments, e.g.
/// conf/bsc_names_speech32.txt), or a comma-separated list of names or of
/// 0-based indices and inclusive ranges ("0:3,7").  Names are looked up in
/// `names_file` (the names of the target archive's columns, e.g.
/// conf/bsc_names_51.txt).  *columns gets the indices in the order given
/// (empty for all columns); *names their names where known.
void ResolveTargetColumns(const std::string &spec, const std::string &names_file,
                          std::vector<int32> *columns,
                          std::vector<std::string> *names);

/// The output columns named by `spec` (--frame-weight-columns): comma-
/// separated names, looked up in `names` (the learned columns' names, in
/// output order), or 0-based indices below `num_columns`.  Returns them
/// sorted; throws, naming the entry, on an unknown name, an index out of
/// range or a repeat.
std::vector<int32> ResolveWeightedColumns(const std::string &spec,
                                          const std::vector<std::string> &names,
                                          int32 num_columns);

/// Checks one utterance and brings it to the form training uses: features
/// of `input_dim` columns, finite; targets finite, with the selected
/// `columns` (empty: all, and then `num_target_cols` columns if it is > 0);
/// frame counts within `length_tolerance` of each other, both trimmed to the
/// shorter.  Returns "" if usable, else the reason, naming the key and the
/// sizes, for the caller's per-key warning.
std::string PrepareRegressUtterance(const std::string &key, int32 input_dim,
                                    const std::vector<int32> &columns,
                                    int32 num_target_cols,
                                    int32 length_tolerance, MatrixF *feats,
                                    MatrixF *targets);

/// Counts of one pass over the tables.
struct RegressPassCounts {
  int32 num_done = 0, num_failed = 0;
  int64 num_frames = 0;
};

/// Reads a feature table and the matching target table (looked up by key)
/// in feature order, from the `skip`-th key on, for `count` keys (-1: to the
/// end).  Each usable utterance (PrepareRegressUtterance(); a key with no
/// targets fails) goes to fn(key, feats, targets); each failure is a
/// warning naming the key.  The target column count is fixed by the first
/// usable utterance when `columns` is empty.  Throws if the tables cannot be
/// read to the end.
RegressPassCounts ForEachRegressUtterance(
    const std::string &feats_rspecifier, const std::string &targets_rspecifier,
    const std::vector<int32> &columns, int32 input_dim, int32 length_tolerance,
    int32 skip, int32 count,
    const std::function<void(const std::string &, const MatrixF &,
                             const MatrixF &)> &fn);

/// Per-column median of the target rows seen, estimated from a deterministic
/// subsample of at most `max_rows` rows (every stride-th row, the stride
/// doubling as the sample fills), so that memory stays bounded on any
/// corpus.
class TargetMedian {
 public:
  explicit TargetMedian(int32 max_rows = 65536) : max_rows_(max_rows) {}
  void Add(const MatrixF &targets);
  /// The medians (the lower middle value for an even count); throws if no
  /// rows were seen.
  void Get(VectorF *median) const;

 private:
  int32 max_rows_;
  int64 seen_ = 0, stride_ = 1;
  std::vector<VectorF> rows_;
};

/// The (input, target) frames of one data set, where the input is the
/// activation at the bottom of the trainable part.  The first `max_bytes`
/// are held in memory; the rest goes to an archive `spill_path` (binary
/// float matrices, input and target columns side by side), which is needed
/// only if the data exceed the budget and is deleted with the cache.
class RegressCache {
 public:
  RegressCache(size_t max_bytes, const std::string &spill_path);
  ~RegressCache();
  void Add(const std::string &key, const MatrixF &inputs,
           const MatrixF &targets);
  /// Ends writing (closes the spill archive).
  void Finish();
  int32 NumUtterances() const { return num_utts_; }
  int64 NumFrames() const { return num_frames_; }
  size_t MemoryBytes() const { return mem_bytes_; }
  /// Calls fn(inputs, targets) for every utterance: those in memory in an
  /// order shuffled by `seed` (0: stored order), then those on disk in order.
  void ForEach(uint32 seed,
               const std::function<void(const MatrixF &, const MatrixF &)> &fn)
      const;

 private:
  struct Utt {
    MatrixF inputs, targets;
  };
  size_t max_bytes_, mem_bytes_ = 0;
  std::string spill_path_;
  std::vector<Utt> mem_;
  struct Spill;
  std::unique_ptr<Spill> spill_;
  int32 num_utts_ = 0, num_spilled_ = 0, input_dim_ = -1;
  int64 num_frames_ = 0;
};

/// MAE training of the regressor; the learning rate multiplies the
/// minibatch's mean gradient (see ComputeMae()).
struct MaeTrainOptions : FrameSgdOptions {
  MaeTrainOptions() : FrameSgdOptions(0.02, 0.9, 2) {}
  /// The output columns whose gradients the frame weights scale (indices
  /// into the network's outputs; empty: every column).  Set by the program
  /// from --frame-weight-columns, which names them.
  std::vector<int32> weighted_columns;
  void Register(OptionsItf *opts) {
    FrameSgdOptions::Register(
        opts, "Learning rate (of the minibatch's mean MAE gradient)", false);
  }
};

// ---------------------------------------------------------------- data sets

/// Visits the utterances of one pass as fn(inputs, targets), inputs being
/// the activations at the bottom of the trainable part.  `seed` varies the
/// order between epochs where the source can (the cache); 0: fixed order.
typedef std::function<void(
    uint32 seed, const std::function<void(const MatrixF &, const MatrixF &)> &)>
    RegressPass;


/// Where the training and held-out frames come from and how they are kept.
struct RegressDataOptions {
  /// Held-out tables (both or neither); not registered here: the trainer
  /// copies them from TrainerIoOptions (--cv-feats, --cv-targets).
  std::string cv_feats, cv_targets;
  /// Or: hold out the first N utterances of the training tables.
  int32 held_out_utts = 0;
  /// Memory for the cached frozen-part outputs and targets, in MB.
  double cache_mb = 4096;
  /// Where the cache beyond cache_mb goes (default: the caller's directory).
  std::string cache_dir;
  /// Per-utterance weight vectors (one per training frame, >= 0): frame r of
  /// a minibatch contributes w_r / mean(w) of its MAE gradient, so frames
  /// that matter more to a viewer (closed lips, say) pull harder.  The
  /// held-out MAE stays unweighted.  Empty: every frame weighs 1.
  std::string frame_weights;
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// The training and held-out passes of regression training.  The passes
/// deliver the output of components [0, begin) of the regressor, which are
/// fixed (frozen or parameter-free).  With a cache (cache_mb > 0 or a
/// cache_dir) the data are read and run through that part once, here; with
/// neither, every pass reads the tables and runs it again.  Either way the
/// constructor reads the training set once, checking every utterance
/// (per-key warnings) and sampling the targets for their median.
class RegressDataSets {
 public:
  /// `columns`: ResolveTargetColumns(); `spill_dir`: the directory for the
  /// cache beyond the budget when opts.cache_dir is empty (may be empty).
  /// Throws if a set has no usable utterance or more than
  /// train_opts.max_fail_frac failed.
  RegressDataSets(const RegressDataOptions &opts,
                  const MaeTrainOptions &train_opts,
                  const std::string &feats_rspecifier,
                  const std::string &targets_rspecifier,
                  const std::vector<int32> &columns,
                  const std::string &spill_dir,
                  const Nnet<BaseFloat> &regressor, int32 begin);
  ~RegressDataSets();
  RegressPass Train() const;
  /// Empty if there is no held-out set.
  RegressPass HeldOut() const;
  bool HaveHeldOut() const { return have_cv_; }
  /// Frames of one training pass.
  int64 TrainFrames() const { return train_frames_; }
  /// Per-column median of the training targets (the head's initial bias).
  void GetTargetMedian(VectorF *median) const { median_.Get(median); }

 private:
  RegressPassCounts Read(bool train, const std::function<void(
      const std::string &, const MatrixF &, const MatrixF &)> &fn) const;
  void Check(const RegressPassCounts &c, bool train) const;
  /// The output of the fixed components for `feats` (feats itself if none).
  const MatrixF &RunPrefix(const MatrixF &feats, MatrixF *x) const;
  std::string feats_, targets_, cv_feats_, cv_targets_, weights_;
  std::vector<int32> columns_;
  int32 length_tolerance_, train_skip_, cv_count_, input_dim_;
  double max_fail_frac_;
  bool have_cv_, use_cache_;
  Nnet<BaseFloat> prefix_;  // components [0, begin)
  TargetMedian median_;
  std::unique_ptr<RegressCache> train_cache_, cv_cache_;
  int64 train_frames_ = 0;
};

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_REGRESS_DATA_H_
