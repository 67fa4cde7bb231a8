// nnet/nnet-regress-data.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nnet/nnet-regress-data.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "base/log.h"
#include "base/timer.h"
#include "matrix/table-types.h"
#include "nnet/nnet-regress-model.h"
#include "util/file-utils.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

// ----------------------------------------------------------- target data

void ResolveTargetColumns(const std::string &spec, const std::string &names_file,
                          std::vector<int32> *columns,
                          std::vector<std::string> *names) {
  columns->clear();
  names->clear();
  auto read_names = [](const std::string &file) {
    std::vector<std::string> out;
    std::istringstream is(ReadWholeFile(file));
    std::string line;
    while (std::getline(is, line)) {
      line = line.substr(0, line.find('#'));
      Trim(&line);
      if (!line.empty()) out.push_back(line);
    }
    if (out.empty()) LK_ERR << "Names file " << file << " names no columns";
    return out;
  };
  std::vector<std::string> all;
  if (!names_file.empty()) all = read_names(names_file);
  if (spec.empty()) {
    *names = all;
    return;
  }
  std::vector<std::string> tokens;
  const bool is_file = spec.find(',') == std::string::npos &&
                       FileExists(spec);
  if (!is_file && spec.find('/') != std::string::npos)
    LK_ERR << "--target-columns: names file " << spec << " does not exist";
  if (is_file) tokens = read_names(spec);
  else SplitStringToVector(spec, ",", true, &tokens);
  if (tokens.empty()) LK_ERR << "--target-columns='" << spec << "' is empty";
  std::map<std::string, int32> index;
  for (size_t i = 0; i < all.size(); i++) {
    if (index.count(all[i]))
      LK_ERR << "Names file " << names_file << " names " << all[i] << " twice";
    index[all[i]] = i;
  }
  for (const std::string &tok : tokens) {
    int32 a, b;
    const size_t colon = tok.find(':');
    if (!is_file && ConvertStringToInteger(tok, &a)) {
      b = a;
    } else if (!is_file && colon != std::string::npos &&
               ConvertStringToInteger(tok.substr(0, colon), &a) &&
               ConvertStringToInteger(tok.substr(colon + 1), &b)) {
      if (b < a) LK_ERR << "--target-columns: bad range " << tok;
    } else {
      if (all.empty())
        LK_ERR << "--target-columns names column '" << tok
               << "' but no --target-names file gives the target columns' "
               << "names";
      auto it = index.find(tok);
      if (it == index.end())
        LK_ERR << "--target-columns: '" << tok << "' is not in "
               << names_file;
      a = b = it->second;
    }
    for (int32 c = a; c <= b; c++) {
      if (c < 0 || (!all.empty() && c >= static_cast<int32>(all.size())))
        LK_ERR << "--target-columns: column " << c << " is out of range"
               << (all.empty() ? std::string()
                               : " (" + names_file + " names " +
                                     std::to_string(all.size()) + ")");
      columns->push_back(c);
      if (!all.empty()) names->push_back(all[c]);
    }
  }
  std::vector<int32> sorted(*columns);
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    LK_ERR << "--target-columns selects a column twice";
}

std::vector<int32> ResolveWeightedColumns(const std::string &spec,
                                          const std::vector<std::string> &names,
                                          int32 num_columns) {
  std::vector<std::string> fields;
  SplitStringToVector(spec, ",", true, &fields);
  std::vector<int32> cols;
  for (const std::string &f : fields) {
    int32 c = -1;
    if (!ConvertStringToInteger(f, &c)) {
      auto it = std::find(names.begin(), names.end(), f);
      if (it == names.end())
        LK_ERR << "--frame-weight-columns: '" << f << "' is not one of the "
               << "learned columns" << (names.empty() ? " (give indices: the "
               "columns have no names)" : "");
      c = static_cast<int32>(it - names.begin());
    }
    if (c < 0 || c >= num_columns)
      LK_ERR << "--frame-weight-columns: column " << f << " is out of range "
             << "(the network has " << num_columns << " outputs)";
    if (std::find(cols.begin(), cols.end(), c) != cols.end())
      LK_ERR << "--frame-weight-columns: '" << f << "' is given twice";
    cols.push_back(c);
  }
  if (cols.empty()) LK_ERR << "--frame-weight-columns names no column";
  std::sort(cols.begin(), cols.end());
  return cols;
}

std::string PrepareRegressUtterance(const std::string &key, int32 input_dim,
                                    const std::vector<int32> &columns,
                                    int32 num_target_cols,
                                    int32 length_tolerance, MatrixF *feats,
                                    MatrixF *targets) {
  std::ostringstream why;
  why << "Utterance " << key << ": ";
  if (feats->cols() != input_dim) {
    why << "features have dim " << feats->cols() << ", the model expects "
        << input_dim;
    return why.str();
  }
  if (!feats->allFinite()) {
    why << "features contain NaN or infinity";
    return why.str();
  }
  if (!columns.empty()) {
    const int32 max_col = *std::max_element(columns.begin(), columns.end());
    if (targets->cols() <= max_col) {
      why << "targets have " << targets->cols() << " columns, --target-columns "
          << "needs column " << max_col;
      return why.str();
    }
    MatrixF sel(targets->rows(), columns.size());
    for (size_t j = 0; j < columns.size(); j++)
      sel.col(j) = targets->col(columns[j]);
    targets->swap(sel);
  } else if (num_target_cols > 0 && targets->cols() != num_target_cols) {
    why << "targets have " << targets->cols() << " columns, the others have "
        << num_target_cols;
    return why.str();
  }
  if (targets->cols() == 0) {
    why << "targets have no columns";
    return why.str();
  }
  if (!targets->allFinite()) {
    for (Eigen::Index r = 0; r < targets->rows(); r++)
      if (!targets->row(r).allFinite()) {
        why << "targets contain NaN or infinity (frame " << r << ")";
        break;
      }
    return why.str();
  }
  const int32 nf = feats->rows(), nt = targets->rows();
  if (std::abs(nf - nt) > length_tolerance) {
    why << nf << " feature frames but " << nt << " target frames "
        << "(--length-tolerance=" << length_tolerance << ")";
    return why.str();
  }
  const int32 frames = std::min(nf, nt);
  if (frames == 0) {
    why << "no frames";
    return why.str();
  }
  if (nf > frames) feats->conservativeResize(frames, Eigen::NoChange);
  if (nt > frames) targets->conservativeResize(frames, Eigen::NoChange);
  return "";
}

RegressPassCounts ForEachRegressUtterance(
    const std::string &feats_rspecifier, const std::string &targets_rspecifier,
    const std::vector<int32> &columns, int32 input_dim, int32 length_tolerance,
    int32 skip, int32 count,
    const std::function<void(const std::string &, const MatrixF &,
                             const MatrixF &)> &fn) {
  SequentialBaseFloatMatrixReader feats_reader(feats_rspecifier);
  RandomAccessBaseFloatMatrixReader target_reader(targets_rspecifier);
  RegressPassCounts counts;
  int32 index = 0, num_cols = -1;
  MatrixF feats, targets;
  for (; !feats_reader.Done(); feats_reader.Next(), index++) {
    if (index < skip) continue;
    if (count >= 0 && index >= skip + count) break;
    const std::string key = feats_reader.Key();
    if (!target_reader.HasKey(key)) {
      LK_WARN << "Utterance " << key << ": no targets in "
              << targets_rspecifier;
      counts.num_failed++;
      continue;
    }
    feats = feats_reader.Value();
    targets = target_reader.Value(key);
    const std::string why =
        PrepareRegressUtterance(key, input_dim, columns, num_cols,
                                length_tolerance, &feats, &targets);
    if (!why.empty()) {
      LK_WARN << why;
      counts.num_failed++;
      continue;
    }
    if (feats_reader.Value().rows() != targets.rows() ||
        target_reader.Value(key).rows() != targets.rows()) {
      LK_VLOG(1) << "Utterance " << key << ": trimmed to " << targets.rows()
                 << " frames";
    }
    if (num_cols < 0) num_cols = targets.cols();
    fn(key, feats, targets);
    counts.num_done++;
    counts.num_frames += targets.rows();
  }
  // Stopping early (count) leaves the archive unread: only a reader that
  // reached the end can report a truncated table.
  if (feats_reader.Done() && !feats_reader.Close())
    LK_ERR << "Error reading features " << feats_rspecifier;
  return counts;
}

void TargetMedian::Add(const MatrixF &targets) {
  for (Eigen::Index r = 0; r < targets.rows(); r++, seen_++) {
    if (seen_ % stride_ != 0) continue;
    rows_.push_back(targets.row(r).transpose());
    if (static_cast<int32>(rows_.size()) >= max_rows_) {
      // Keep every other sampled row: the sample stays an even subsample.
      size_t k = 0;
      for (size_t i = 0; i < rows_.size(); i += 2) rows_[k++].swap(rows_[i]);
      rows_.resize(k);
      stride_ *= 2;
    }
  }
}

void TargetMedian::Get(VectorF *median) const {
  if (rows_.empty()) LK_ERR << "No target frames to take the median of";
  const int32 dim = rows_[0].size();
  median->resize(dim);
  std::vector<float> col(rows_.size());
  for (int32 d = 0; d < dim; d++) {
    for (size_t i = 0; i < rows_.size(); i++) col[i] = rows_[i](d);
    const size_t mid = (col.size() - 1) / 2;
    std::nth_element(col.begin(), col.begin() + mid, col.end());
    (*median)(d) = col[mid];
  }
}

// ------------------------------------------------------------ RegressCache

struct RegressCache::Spill {
  explicit Spill(const std::string &path) : writer("ark:" + path) {}
  BaseFloatMatrixWriter writer;
};

RegressCache::RegressCache(size_t max_bytes, const std::string &spill_path)
    : max_bytes_(max_bytes), spill_path_(spill_path) {}

RegressCache::~RegressCache() {
  // The spill archive is scratch: it lives as long as the cache.
  if (spill_) {
    spill_->writer.Close();
    std::remove(spill_path_.c_str());
  }
}

void RegressCache::Add(const std::string &key, const MatrixF &inputs,
                       const MatrixF &targets) {
  LK_ASSERT(inputs.rows() == targets.rows());
  if (input_dim_ < 0) input_dim_ = inputs.cols();
  LK_ASSERT(inputs.cols() == input_dim_);
  const size_t bytes = sizeof(BaseFloat) * inputs.rows() *
                       (inputs.cols() + targets.cols());
  num_utts_++;
  num_frames_ += inputs.rows();
  if (num_spilled_ == 0 && mem_bytes_ + bytes <= max_bytes_) {
    mem_.push_back(Utt{inputs, targets});
    mem_bytes_ += bytes;
    return;
  }
  if (spill_path_.empty())
    LK_ERR << "The cache of frozen-network outputs exceeds --cache-mb="
           << max_bytes_ / 1048576.0 << " after " << num_utts_ - 1
           << " utterances; raise --cache-mb, give --cache-dir (or "
           << "--checkpoint-dir) for the rest, or --cache-mb=0 to recompute "
           << "the frozen part every epoch";
  if (!spill_) {
    spill_.reset(new Spill(spill_path_));
    LK_LOG << "Cache beyond " << max_bytes_ / 1048576.0 << " MB goes to "
           << spill_path_;
  }
  MatrixF both(inputs.rows(), inputs.cols() + targets.cols());
  both << inputs, targets;
  spill_->writer.Write(key, both);
  num_spilled_++;
}

void RegressCache::Finish() {
  if (spill_ && !spill_->writer.Close())
    LK_ERR << "Error writing the cache " << spill_path_;
}

void RegressCache::ForEach(
    uint32 seed,
    const std::function<void(const MatrixF &, const MatrixF &)> &fn) const {
  std::vector<size_t> order(mem_.size());
  for (size_t i = 0; i < order.size(); i++) order[i] = i;
  if (seed != 0) {
    std::mt19937 rng(seed);
    for (size_t i = order.size(); i > 1; i--)
      std::swap(order[i - 1], order[rng() % i]);
  }
  for (size_t i : order) fn(mem_[i].inputs, mem_[i].targets);
  if (num_spilled_ == 0) return;
  SequentialBaseFloatMatrixReader reader("ark:" + spill_path_);
  MatrixF in, tgt;
  int32 n = 0;
  for (; !reader.Done(); reader.Next(), n++) {
    const MatrixF &both = reader.Value();
    in = both.leftCols(input_dim_);
    tgt = both.rightCols(both.cols() - input_dim_);
    fn(in, tgt);
  }
  if (!reader.Close() || n != num_spilled_)
    LK_ERR << "The cache " << spill_path_ << " was read back with " << n
           << " of " << num_spilled_ << " utterances";
}

// --------------------------------------------------------- RegressDataSets

void RegressDataOptions::Register(OptionsItf *opts) {
  opts->Register("held-out-utts", &held_out_utts,
                 "Hold out the first N utterances of the feature table "
                 "instead of --cv-feats/--cv-targets");
  opts->Register("cache-mb", &cache_mb,
                 "Memory for the cached frozen-network outputs and targets, "
                 "in MB; beyond it they go to --cache-dir; 0 with no "
                 "--cache-dir: recompute the frozen part every epoch");
  opts->Register("cache-dir", &cache_dir,
                 "Directory for the part of the cache beyond --cache-mb "
                 "(default: --checkpoint-dir); deleted at the end");
  opts->Register("frame-weights", &frame_weights,
                 "Per-utterance weight vectors of the training frames (>= 0), "
                 "e.g. ark:w.ark: each frame's MAE gradient is scaled by its "
                 "weight over the minibatch's mean; the held-out MAE is "
                 "unweighted");
}

void RegressDataOptions::Validate() const {
  if (cv_feats.empty() != cv_targets.empty())
    LK_ERR << "--cv-feats and --cv-targets go together";
  if (held_out_utts < 0) LK_ERR << "--held-out-utts must be >= 0";
  if (held_out_utts > 0 && !cv_feats.empty())
    LK_ERR << "Give --held-out-utts or --cv-feats/--cv-targets, not both";
  if (!(cache_mb >= 0)) LK_ERR << "--cache-mb must be >= 0";
}

std::string RegressDataOptions::ToString() const {
  std::ostringstream os;
  os << "--held-out-utts=" << held_out_utts << " --cache-mb=" << cache_mb
     << " --cache-dir=" << cache_dir << " --frame-weights=" << frame_weights;
  return os.str();
}

RegressDataSets::RegressDataSets(const RegressDataOptions &opts,
                                 const MaeTrainOptions &train_opts,
                                 const std::string &feats_rspecifier,
                                 const std::string &targets_rspecifier,
                                 const std::vector<int32> &columns,
                                 const std::string &spill_dir,
                                 const Nnet<BaseFloat> &regressor, int32 begin)
    : feats_(feats_rspecifier), targets_(targets_rspecifier),
      cv_feats_(opts.cv_feats.empty() ? feats_rspecifier : opts.cv_feats),
      cv_targets_(opts.cv_feats.empty() ? targets_rspecifier : opts.cv_targets),
      weights_(opts.frame_weights),
      columns_(columns), length_tolerance_(train_opts.length_tolerance),
      train_skip_(opts.held_out_utts),
      cv_count_(opts.cv_feats.empty() ? opts.held_out_utts : -1),
      input_dim_(regressor.InputDim()),
      max_fail_frac_(train_opts.max_fail_frac),
      have_cv_(opts.held_out_utts > 0 || !opts.cv_feats.empty()),
      use_cache_(opts.cache_mb > 0 || !opts.cache_dir.empty()),
      prefix_(regressor) {
  opts.Validate();
  LK_ASSERT(begin >= 0 && begin <= regressor.NumComponents());
  while (prefix_.NumComponents() > begin)
    prefix_.RemoveComponent(prefix_.NumComponents() - 1);
  // The passes' inputs are computed once: nothing below `begin` may train.
  LK_ASSERT(FirstTrainable(prefix_) == prefix_.NumComponents());
  if (!use_cache_) {
    // Checks every training utterance and samples the targets; the passes
    // read the tables again.
    RegressPassCounts c = Read(true, [&](const std::string &, const MatrixF &,
                                         const MatrixF &t) {
      median_.Add(weights_.empty() ? t : MatrixF(t.leftCols(t.cols() - 1)));
    });
    Check(c, true);
    train_frames_ = c.num_frames;
    return;
  }
  const std::string dir = opts.cache_dir.empty() ? spill_dir : opts.cache_dir;
  if (!dir.empty()) MakeDirectories(dir);
  const size_t bytes = static_cast<size_t>(std::llround(opts.cache_mb * 1048576.0));
  train_cache_.reset(
      new RegressCache(bytes, dir.empty() ? "" : dir + "/cache-train.ark"));
  cv_cache_.reset(
      new RegressCache(bytes, dir.empty() ? "" : dir + "/cache-heldout.ark"));
  Timer timer;
  int64 frames = 0;
  ProgressLogger progress("frames through the frozen part", 0);
  MatrixF x;
  for (bool train : {true, false}) {
    if (!train && !have_cv_) break;
    RegressCache *cache = train ? train_cache_.get() : cv_cache_.get();
    RegressPassCounts c = Read(
        train, [&](const std::string &key, const MatrixF &f, const MatrixF &t) {
          if (train) median_.Add(weights_.empty() ? t : MatrixF(t.leftCols(t.cols() - 1)));
          cache->Add(key, RunPrefix(f, &x), t);
          frames += t.rows();
          progress.Update(frames);
        });
    cache->Finish();
    Check(c, train);
    if (train) train_frames_ = c.num_frames;
  }
  LK_LOG << "Cached " << train_cache_->NumFrames() << " training and "
         << cv_cache_->NumFrames() << " held-out frames of dim "
         << prefix_.OutputDim() << " in " << timer.Elapsed() << " s ("
         << (train_cache_->MemoryBytes() + cv_cache_->MemoryBytes()) / 1048576.0
         << " MB in memory)";
}

RegressDataSets::~RegressDataSets() = default;

const MatrixF &RegressDataSets::RunPrefix(const MatrixF &feats,
                                          MatrixF *x) const {
  if (prefix_.NumComponents() == 0) return feats;
  prefix_.Feedforward(feats, x);
  return *x;
}

RegressPassCounts RegressDataSets::Read(
    bool train, const std::function<void(const std::string &, const MatrixF &,
                                         const MatrixF &)> &fn) const {
  if (!train || weights_.empty())
    return ForEachRegressUtterance(
        train ? feats_ : cv_feats_, train ? targets_ : cv_targets_, columns_,
        input_dim_,
        length_tolerance_, train ? train_skip_ : 0, train ? -1 : cv_count_, fn);
  // Training frames with weights: the weights ride along as one more target
  // column (through the cache and the shuffle), RunMaeEpoch takes them off.
  RandomAccessBaseFloatVectorReader weights(weights_);
  MatrixF tw;
  int64 num_missing = 0;
  RegressPassCounts c = ForEachRegressUtterance(
      feats_, targets_, columns_, input_dim_, length_tolerance_, train_skip_, -1,
      [&](const std::string &key, const MatrixF &f, const MatrixF &t) {
        const bool have = weights.HasKey(key);
        if (!have) {
          // Counted and reported, not fatal per key: the pass checks totals.
          ++num_missing;
          LK_WARN << "utterance " << key << ": no frame weights in " << weights_
                  << "; its frames weigh 1";
        }
        tw.resize(t.rows(), t.cols() + 1);
        tw.leftCols(t.cols()) = t;
        tw.col(t.cols()).setOnes();
        if (have) {
          const VectorF &w = weights.Value(key);
          if (w.size() < t.rows() - length_tolerance_ || w.size() == 0)
            LK_ERR << "utterance " << key << ": " << w.size()
                   << " frame weights for " << t.rows() << " frames in " << weights_;
          for (Eigen::Index r = 0; r < t.rows(); ++r) {
            const float v = w(std::min<Eigen::Index>(r, w.size() - 1));
            if (!(v >= 0.0f && std::isfinite(v)))
              LK_ERR << "utterance " << key << ": frame weight " << v << " at frame "
                     << r << " in " << weights_ << " (expected >= 0)";
            tw(r, t.cols()) = v;
          }
        }
        fn(key, f, tw);
      });
  if (num_missing > 0)
    LK_WARN << num_missing << " training utterances had no frame weights in " << weights_;
  return c;
}

void RegressDataSets::Check(const RegressPassCounts &c, bool train) const {
  CheckPassFailures(c.num_done, c.num_failed, max_fail_frac_,
                    train ? "training" : "held-out");
}

RegressPass RegressDataSets::Train() const {
  if (use_cache_)
    return [this](uint32 seed, const std::function<void(const MatrixF &,
                                                        const MatrixF &)> &fn) {
      train_cache_->ForEach(seed, fn);
    };
  return [this](uint32, const std::function<void(const MatrixF &,
                                                 const MatrixF &)> &fn) {
    MatrixF x;
    Check(Read(true, [&](const std::string &, const MatrixF &f,
                         const MatrixF &t) {
            fn(RunPrefix(f, &x), t);
          }),
          true);
  };
}

RegressPass RegressDataSets::HeldOut() const {
  if (!have_cv_) return RegressPass();
  if (use_cache_)
    return [this](uint32, const std::function<void(const MatrixF &,
                                                   const MatrixF &)> &fn) {
      cv_cache_->ForEach(0, fn);
    };
  return [this](uint32, const std::function<void(const MatrixF &,
                                                 const MatrixF &)> &fn) {
    MatrixF x;
    Check(Read(false, [&](const std::string &, const MatrixF &f,
                          const MatrixF &t) {
            fn(RunPrefix(f, &x), t);
          }),
          false);
  };
}
}  // namespace lipkit
