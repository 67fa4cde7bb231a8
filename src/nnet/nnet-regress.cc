// nnet/nnet-regress.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nnet/nnet-regress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "base/log.h"
#include "base/timer.h"
#include "matrix/table-types.h"
#include "util/file-utils.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

namespace {

bool IsAffineOrLinear(const Component<BaseFloat> &c) {
  const std::string t = c.Type();
  return t == "<AffineTransform>" || t == "<LinearTransform>";
}

UpdatableComponent<BaseFloat> *AsUpdatable(Component<BaseFloat> *c) {
  return c->IsUpdatable() ? static_cast<UpdatableComponent<BaseFloat> *>(c)
                          : nullptr;
}

bool IsTrainable(const Component<BaseFloat> &c) {
  return c.IsUpdatable() &&
         !static_cast<const UpdatableComponent<BaseFloat> &>(c).IsFrozen();
}

}  // namespace

// -------------------------------------------------------- RegressorOptions

void RegressorOptions::Register(OptionsItf *opts) {
  opts->Register("cut-at", &cut_at,
                 "Index (0-based) of the last acoustic-model component kept, "
                 "the bottleneck; -1: the last <AffineTransform>/"
                 "<LinearTransform> of the smallest output dim before the "
                 "classification layer");
  opts->Register("unfreeze-top", &unfreeze_top,
                 "Also train this many components with parameters directly "
                 "below the head");
  opts->Register("random-init", &random_init,
                 "Re-initialise every layer and train them all (the "
                 "random-initialisation baseline)");
  opts->Register("seed", &seed, "Seed of --random-init and of a random head");
  opts->Register("head-param-stddev", &head_param_stddev,
                 "Standard deviation of the head's initial weights (0: zero "
                 "weights, bias = median of the training targets)");
  opts->Register("context", &context,
                 "Frames of the bottleneck the head sees, comma-separated "
                 "offsets (e.g. -8,-4,0,4,8); 0: the current frame only (the "
                 "paper's)");
  opts->Register("head-hidden-dim", &head_hidden_dim,
                 "Units of a hidden SELU layer in the head; 0: a linear head "
                 "(the paper's)");
}

void RegressorOptions::Validate() const {
  if (cut_at < -1) LK_ERR << "--cut-at must be >= 0 or -1, got " << cut_at;
  if (unfreeze_top < 0)
    LK_ERR << "--unfreeze-top must be >= 0, got " << unfreeze_top;
  if (random_init && unfreeze_top > 0)
    LK_ERR << "--random-init trains every layer; --unfreeze-top does not "
           << "apply";
  if (!(head_param_stddev >= 0))
    LK_ERR << "--head-param-stddev must be >= 0";
  if (head_hidden_dim < 0 || head_hidden_dim > 65536)
    LK_ERR << "--head-hidden-dim must be in [0, 65536], got "
           << head_hidden_dim;
  if (ParseContextOffsets(context).size() > 1 &&
      (random_init || unfreeze_top > 0))
    LK_ERR << "--context=" << context << " splices the bottleneck's output, "
           << "so the layers below it stay frozen; it cannot be combined "
           << "with --random-init or --unfreeze-top";
}

std::string RegressorOptions::ToString() const {
  std::ostringstream os;
  os << "--cut-at=" << cut_at << " --unfreeze-top=" << unfreeze_top
     << " --random-init=" << (random_init ? "true" : "false")
     << " --seed=" << seed << " --head-param-stddev=" << head_param_stddev
     << " --context=" << context << " --head-hidden-dim=" << head_hidden_dim;
  return os.str();
}

// -------------------------------------------------------- the regressor

int32 FindBottleneck(const Nnet<BaseFloat> &am) {
  const int32 n = am.NumComponents();
  if (n == 0) LK_ERR << "The model is empty: no bottleneck";
  const std::string last = am.GetComponent(n - 1).Type();
  if (last != "<Softmax>" && last != "<LogSoftmax>")
    LK_ERR << "No bottleneck found automatically: the model ends in " << last
           << ", not in <Softmax> or <LogSoftmax> (is it an acoustic "
           << "model?); give --cut-at";
  int32 c = n - 1;
  while (c >= 0 && !am.GetComponent(c).IsUpdatable()) c--;
  if (c < 0 || !IsAffineOrLinear(am.GetComponent(c)))
    LK_ERR << "No bottleneck found: the model has no <AffineTransform> or "
           << "<LinearTransform> classification layer before its " << last;
  const int32 classifier = c;
  int32 best = -1;
  for (int32 i = 0; i < classifier; i++) {
    const Component<BaseFloat> &comp = am.GetComponent(i);
    if (!IsAffineOrLinear(comp)) continue;
    if (best < 0 || comp.OutputDim() <= am.GetComponent(best).OutputDim())
      best = i;
  }
  if (best < 0)
    LK_ERR << "No bottleneck found: no <AffineTransform> or <LinearTransform> "
           << "lies below the classification layer (component " << classifier
           << "); give --cut-at";
  return best;
}

void RandomizeParams(uint32 seed, Nnet<BaseFloat> *nnet) {
  GaussRandom rng(seed);
  for (int32 c = 0; c < nnet->NumComponents(); c++) {
    UpdatableComponent<BaseFloat> *u = AsUpdatable(&nnet->GetComponent(c));
    if (!u) continue;
    MatrixF *w = u->mutable_weights();
    // The weights are out x fan-in for every updatable type (the
    // convolution's rows are filters over one patch).
    const double stddev = 1.0 / std::sqrt(static_cast<double>(w->cols()));
    for (Eigen::Index i = 0; i < w->rows(); i++)
      for (Eigen::Index j = 0; j < w->cols(); j++)
        (*w)(i, j) = static_cast<BaseFloat>(stddev * rng.Next());
    if (u->HasBias()) u->mutable_bias()->setZero();
  }
}

std::vector<int32> ParseContextOffsets(const std::string &context) {
  std::vector<std::string> fields;
  SplitStringToVector(context, ",", false, &fields);
  std::vector<int32> offsets;
  for (const std::string &f : fields) {
    int32 o = 0;
    if (!ConvertStringToInteger(f, &o) || o < -100 || o > 100 ||
        (!offsets.empty() && o <= offsets.back()))
      LK_ERR << "--context expects increasing comma-separated frame offsets "
             << "within +-100, such as -8,-4,0,4,8; got '" << context << "'";
    offsets.push_back(o);
  }
  if (offsets.empty())
    LK_ERR << "--context is empty; give 0 for the current frame only";
  return offsets;
}

void MakeRegressorBody(const Nnet<BaseFloat> &am, const RegressorOptions &opts,
                       Nnet<BaseFloat> *body) {
  opts.Validate();
  const int32 n = am.NumComponents();
  int32 cut = opts.cut_at;
  if (cut < 0) {
    cut = FindBottleneck(am);
    LK_LOG << "Bottleneck: component " << cut << " ("
           << am.GetComponent(cut).Type() << ", output dim "
           << am.GetComponent(cut).OutputDim() << ")";
  } else if (cut >= n) {
    LK_ERR << "--cut-at=" << cut << " but the model has " << n
           << " components (0.." << n - 1 << ")";
  }
  *body = am;
  while (body->NumComponents() > cut + 1)
    body->RemoveComponent(body->NumComponents() - 1);
  LK_LOG << "Kept components 0.." << cut << " of " << n << " (removed "
         << n - cut - 1 << "); the features go in at dim " << body->InputDim()
         << ", the head gets dim " << body->OutputDim();
  const int32 begin = body->FrameLocalBegin();
  int32 num_updatable = 0;
  for (int32 c = 0; c < body->NumComponents(); c++)
    if (body->GetComponent(c).IsUpdatable()) {
      if (c >= begin) num_updatable++;
      body->SetFrozen(c, true);
    }
  if (opts.random_init) {
    RandomizeParams(opts.seed, body);
    for (int32 c = begin; c < body->NumComponents(); c++)
      if (body->GetComponent(c).IsUpdatable()) body->SetFrozen(c, false);
    LK_LOG << "Random initialisation (seed " << opts.seed << "): all "
           << num_updatable << " layers with parameters are trained";
    return;
  }
  if (opts.unfreeze_top > num_updatable)
    LK_ERR << "--unfreeze-top=" << opts.unfreeze_top << " but only "
           << num_updatable << " components below the head have trainable "
           << "parameters";
  int32 left = opts.unfreeze_top;
  for (int32 c = body->NumComponents() - 1; c >= begin && left > 0; c--)
    if (body->GetComponent(c).IsUpdatable()) {
      body->SetFrozen(c, false);
      LK_LOG << "Unfrozen: component " << c << " ("
             << body->GetComponent(c).Type() << ")";
      left--;
    }
  const std::vector<int32> offsets = ParseContextOffsets(opts.context);
  if (offsets.size() > 1 || offsets[0] != 0) {
    const int32 d = body->OutputDim();
    std::unique_ptr<SpliceComponent<BaseFloat>> splice(
        new SpliceComponent<BaseFloat>(d, d));
    splice->SetOffsets(offsets);
    body->AppendComponent(std::move(splice));
    LK_LOG << "Context: the head sees the bottleneck at frame offsets "
           << opts.context << " (dim " << body->OutputDim() << ")";
  }
}

void AppendHeadHiddenLayer(int32 dim, uint32 seed, Nnet<BaseFloat> *nnet) {
  if (dim <= 0) LK_ERR << "A hidden layer needs >= 1 unit, got " << dim;
  const int32 in = nnet->OutputDim();
  std::unique_ptr<AffineComponent<BaseFloat>> affine(
      new AffineComponent<BaseFloat>(in, dim, true));
  MatrixF *w = affine->mutable_weights();
  w->resize(dim, in);
  GaussRandom rng(seed);
  const double stddev = 1.0 / std::sqrt(static_cast<double>(in));
  for (Eigen::Index i = 0; i < w->rows(); i++)
    for (Eigen::Index j = 0; j < w->cols(); j++)
      (*w)(i, j) = static_cast<BaseFloat>(stddev * rng.Next());
  affine->mutable_bias()->setZero(dim);
  affine->SetFrozen(false);
  nnet->AppendComponent(std::move(affine));
  nnet->AppendComponent(std::unique_ptr<Component<BaseFloat>>(
      new SeluComponent<BaseFloat>(dim, dim)));
}

void AppendRegressionHead(const VectorF &bias, double stddev, uint32 seed,
                          Nnet<BaseFloat> *nnet) {
  if (bias.size() == 0) LK_ERR << "The regression head needs >= 1 output";
  std::unique_ptr<AffineComponent<BaseFloat>> head(
      new AffineComponent<BaseFloat>(nnet->OutputDim(), bias.size(), true));
  MatrixF *w = head->mutable_weights();
  w->setZero(bias.size(), nnet->OutputDim());
  if (stddev > 0) {
    GaussRandom rng(seed);
    for (Eigen::Index i = 0; i < w->rows(); i++)
      for (Eigen::Index j = 0; j < w->cols(); j++)
        (*w)(i, j) = static_cast<BaseFloat>(stddev * rng.Next());
  }
  *head->mutable_bias() = bias;
  head->SetFrozen(false);
  nnet->AppendComponent(std::move(head));
}

int32 FirstTrainable(const Nnet<BaseFloat> &nnet) {
  for (int32 c = 0; c < nnet.NumComponents(); c++)
    if (IsTrainable(nnet.GetComponent(c))) return c;
  return nnet.NumComponents();
}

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

// ------------------------------------------------------------- training

MaeEpochResult RunMaeEpoch(const RegressPass &pass, bool train,
                           const MaeTrainOptions &opts, double learn_rate,
                           uint32 seed, int64 expected_frames, int32 begin,
                           Nnet<BaseFloat> *nnet) {
  Timer timer;
  const int32 n = nnet->NumComponents(), mb = opts.minibatch_size;
  LK_ASSERT(begin >= nnet->FrameLocalBegin() && begin < n);
  SgdOptions sgd;
  sgd.learn_rate = learn_rate;
  sgd.momentum = opts.momentum;
  if (train) nnet->ResetMomentum();
  std::unique_ptr<FrameShuffleBuffer> buffer;
  const int32 input_dim = nnet->DimAt(begin);
  ProgressLogger progress(train ? "training frames" : "held-out frames",
                          expected_frames);
  MaeEpochResult res;
  MatrixF x, t, out, diff;
  const int32 out_dim = nnet->OutputDim();
  VectorF w;
  auto run_batch = [&](int32 count) {
    buffer->Take(count, input_dim, &x, &t);
    // Frame weights ride in a last target column (RegressDataOptions).
    const bool weighted = t.cols() == out_dim + 1;
    if (weighted) {
      w = t.col(out_dim);
      t.conservativeResize(Eigen::NoChange, out_dim);
    }
    if (train) {
      const MatrixF &y = nnet->Propagate(x, begin);
      ComputeMae(y, t, &res.stats, &diff);
      if (weighted) {
        // Each frame's gradient times its weight over the minibatch's mean
        // weight (all zero: no step).
        const double sum = w.cast<double>().sum();
        const float scale = sum > 0 ? static_cast<float>(w.size() / sum) : 0.0f;
        diff.array().colwise() *= w.array() * scale;
      }
      nnet->Backprop(diff, n, sgd);
    } else {
      nnet->Feedforward(x, &out, begin);
      ComputeMae(out, t, &res.stats, static_cast<MatrixF *>(nullptr));
    }
    progress.Update(res.stats.num_frames);
  };
  pass(train ? seed : 0, [&](const MatrixF &inputs, const MatrixF &targets) {
    if (inputs.cols() != nnet->DimAt(begin))
      LK_ERR << "Training inputs have dim " << inputs.cols()
             << ", component " << begin << " expects " << nnet->DimAt(begin);
    if (targets.cols() != nnet->OutputDim() &&
        !(train && targets.cols() == nnet->OutputDim() + 1))
      LK_ERR << "Targets have " << targets.cols() << " columns, the network "
             << "outputs " << nnet->OutputDim();
    if (!buffer)
      buffer.reset(new FrameShuffleBuffer(train ? opts.randomizer_size : mb,
                                          inputs.cols() + targets.cols(), false,
                                          seed));
    buffer->Add(inputs, targets);
    if (!train || buffer->Full()) {
      if (train) buffer->Shuffle();
      while (buffer->NumFrames() >= mb) run_batch(mb);
    }
  });
  if (!buffer) LK_ERR << "No frames in the pass";
  if (train) buffer->Shuffle();
  while (buffer->NumFrames() > 0) run_batch(mb);
  res.seconds = timer.Elapsed();
  return res;
}

namespace {

EpochStats MaeEpochStats(const MaeEpochResult &r) {
  EpochStats s;
  s.loss = s.objective = r.stats.Mae();
  s.frames = r.stats.num_frames;
  s.seconds = r.seconds;
  return s;
}

}  // namespace

EpochStats MaeEpochObjective::Train(int32 iter, double learn_rate,
                                    int64 expected_frames,
                                    Nnet<BaseFloat> *nnet) {
  const MaeEpochResult tr =
      RunMaeEpoch(train_, true, opts_, learn_rate, opts_.randomizer_seed + iter,
                  expected_frames, begin_, nnet);
  LK_LOG << "Epoch " << iter << ": training MAE " << tr.stats.Mae() << ", "
         << tr.stats.num_frames << " frames in " << tr.seconds << " s ("
         << static_cast<int64>(tr.FramesPerSecond())
         << " frames/s), learning rate " << learn_rate;
  return MaeEpochStats(tr);
}

EpochStats MaeEpochObjective::HeldOut(int32 iter, Nnet<BaseFloat> *nnet) {
  const MaeEpochResult cv =
      RunMaeEpoch(heldout_, false, opts_, 0.0, 0, 0, begin_, nnet);
  if (iter == 0)
    LK_LOG << "Epoch 0 (initial model): held-out MAE " << cv.stats.Mae()
           << " over " << cv.stats.num_frames << " frames";
  return MaeEpochStats(cv);
}

void MaeEpochObjective::CheckResumed(const Nnet<BaseFloat> &saved,
                                     const Nnet<BaseFloat> &built,
                                     const std::string &dir) const {
  if (saved.NumComponents() != built.NumComponents() ||
      saved.InputDim() != built.InputDim() ||
      saved.OutputDim() != built.OutputDim() ||
      FirstTrainable(saved) != FirstTrainable(built))
    LK_ERR << "Cannot resume from " << dir << ": its model ("
           << saved.NumComponents() << " components, " << saved.InputDim()
           << " -> " << saved.OutputDim() << ") is not the one this run builds ("
           << built.NumComponents() << " components, " << built.InputDim()
           << " -> " << built.OutputDim() << "); use a new --checkpoint-dir";
}

void TrainMaeNewbob(const RegressPass &train, const RegressPass &heldout,
                    const MaeTrainOptions &opts, const NewbobOptions &newbob,
                    const std::string &dir, int32 begin,
                    Nnet<BaseFloat> *nnet, int64 train_frames) {
  opts.Validate();
  MaeEpochObjective objective(train, heldout, opts, begin);
  EpochDriverOptions driver =
      NewbobSchedule(newbob, opts.learn_rate, train_frames);
  driver.dir = dir;
  RunEpochs(driver, &objective, nnet);
}

}  // namespace lipkit
