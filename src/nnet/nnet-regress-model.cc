// nnet/nnet-regress-model.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nnet/nnet-regress-model.h"

#include <cmath>
#include <memory>
#include <sstream>

#include "base/log.h"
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
  std::vector<int32> offsets;
  bool ok = SplitStringToIntegers(context, ",", false, &offsets);
  for (size_t k = 0; ok && k < offsets.size(); k++)
    ok = offsets[k] >= -100 && offsets[k] <= 100 &&
         (k == 0 || offsets[k] > offsets[k - 1]);
  if (!ok)
    LK_ERR << "--context expects increasing comma-separated frame offsets "
           << "within +-100, such as -8,-4,0,4,8; got '" << context << "'";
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
}  // namespace lipkit
