// nnetbin/nnet-regress.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <algorithm>
#include <cmath>
#include <iostream>

#include "base/log.h"
#include "base/timer.h"
#include "nnet/nnet-math.h"
#include "nnet/nnet-regress.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

namespace lipkit {
namespace {

// Throws if a pass over the tables used nothing or failed too often.
void CheckCounts(const RegressPassCounts &c, const char *what,
                 double max_fail_frac) {
  const int32 total = c.num_done + c.num_failed;
  if (c.num_done == 0)
    LK_ERR << "No usable " << what << " utterances (" << c.num_failed
           << " failed)";
  if (c.num_failed > max_fail_frac * total)
    LK_ERR << c.num_failed << " of " << total << " " << what
           << " utterances failed (--max-fail-frac=" << max_fail_frac << ")";
}

}  // namespace
}  // namespace lipkit

int main(int argc, char *argv[]) {
  using namespace lipkit;
  PreferFastBlasKernels(argv);
  try {
    const char *usage =
        "Adapt an acoustic model to blendshape-coefficient (BSC) regression:\n"
        "cut it at the bottleneck (--cut-at, or the last Affine/Linear layer\n"
        "of the smallest output dim below the classification layer), freeze\n"
        "what remains, append a linear head with as many outputs as target\n"
        "columns and train it with mean absolute error by minibatch SGD and\n"
        "the newbob schedule on held-out MAE (--unfreeze-top=k also trains\n"
        "the k layers below the head; --random-init=true re-initialises and\n"
        "trains every layer: the baseline).  The frozen part's outputs are\n"
        "computed once and cached (--cache-mb, spill to --cache-dir).\n"
        "Targets are float matrices, one row per feature frame.\n"
        "\n"
        "Usage: nnet-regress [options] <am-model-in> <feature-rspecifier> "
        "<bsc-targets-rspecifier> <model-out>\n"
        "e.g.: nnet-regress --held-out-utts=2 --max-iters=3 "
        "../nnet/tiny.nnet ark:../nnet/feats.ark ark:bsc.ark -\n";
    ParseOptions po(usage);
    RegressorOptions reg;
    MaeTrainOptions opts;
    NewbobOptions newbob;
    reg.Register(&po);
    opts.Register(&po);
    newbob.Register(&po);
    std::string cv_feats, cv_targets, checkpoint_dir, cache_dir,
        target_columns, target_names;
    int32 held_out_utts = 0, num_threads = 1;
    double cache_mb = 4096;
    bool binary = true;
    po.Register("cv-feats", &cv_feats, "Held-out feature rspecifier");
    po.Register("cv-targets", &cv_targets, "Held-out BSC targets rspecifier");
    po.Register("held-out-utts", &held_out_utts,
                "Hold out the first N utterances of the feature table "
                "instead of --cv-feats/--cv-targets");
    po.Register("target-columns", &target_columns,
                "Target columns to learn: a names file (one per line), or a "
                "comma-separated list of names or 0-based indices (a:b "
                "inclusive); empty: all");
    po.Register("target-names", &target_names,
                "Names of the target matrices' columns, one per line (e.g. "
                "conf/bsc_names_51.txt), for names in --target-columns");
    po.Register("cache-mb", &cache_mb,
                "Memory for the cached frozen-network outputs and targets, "
                "in MB; beyond it they go to --cache-dir; 0 with no "
                "--cache-dir: recompute the frozen part every epoch");
    po.Register("cache-dir", &cache_dir,
                "Directory for the part of the cache beyond --cache-mb "
                "(default: --checkpoint-dir); deleted at the end");
    po.Register("checkpoint-dir", &checkpoint_dir,
                "Directory for per-epoch models, state and curve.tsv; an "
                "existing state there is resumed");
    po.Register("binary", &binary, "Write the model in binary");
    po.Register("num-threads", &num_threads, "OpenBLAS threads");
    po.Read(argc, argv);
    if (po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    reg.Validate();
    opts.Validate();
    newbob.Validate();
    if (cv_feats.empty() != cv_targets.empty())
      LK_ERR << "--cv-feats and --cv-targets go together";
    if (held_out_utts < 0) LK_ERR << "--held-out-utts must be >= 0";
    if (held_out_utts > 0 && !cv_feats.empty())
      LK_ERR << "Give --held-out-utts or --cv-feats/--cv-targets, not both";
    if (!(cache_mb >= 0)) LK_ERR << "--cache-mb must be >= 0";
    SetBlasThreads(num_threads);
    const std::string feats = po.GetArg(2), targets = po.GetArg(3);

    Nnet<BaseFloat> am, nnet;
    am.Read(po.GetArg(1));
    MakeRegressorBody(am, reg, &nnet);
    std::vector<int32> columns;
    std::vector<std::string> names;
    ResolveTargetColumns(target_columns, target_names, &columns, &names);
    // Everything below the lowest trainable component is fixed: the passes
    // deliver its output.
    const int32 begin = std::max(FirstTrainable(nnet), nnet.FrameLocalBegin());
    const int32 in_dim = nnet.InputDim();
    LK_LOG << "Training components " << begin << ".." << nnet.NumComponents()
           << " (the head is component " << nnet.NumComponents()
           << ") on the output of components 0.." << begin - 1 << ", dim "
           << nnet.DimAt(begin);
    LK_LOG << "Options: " << reg.ToString() << " " << opts.ToString() << " "
           << newbob.ToString() << " --num-threads=" << num_threads << " ("
           << DescribeBlas() << ")";

    // The data sets: training keys from `skip` on, held-out keys first
    // (--held-out-utts) or from the --cv tables.
    const bool have_cv = held_out_utts > 0 || !cv_feats.empty();
    const std::string hf = cv_feats.empty() ? feats : cv_feats,
                      ht = cv_feats.empty() ? targets : cv_targets;
    const int32 train_skip = held_out_utts, cv_count = cv_feats.empty() ? held_out_utts : -1;
    const bool use_cache = cache_mb > 0 || !cache_dir.empty();
    const std::string spill_dir = cache_dir.empty() ? checkpoint_dir : cache_dir;
    auto spill = [&](const char *name) {
      return spill_dir.empty() ? std::string() : spill_dir + "/" + name;
    };
    const size_t cache_bytes = static_cast<size_t>(std::llround(cache_mb * 1048576.0));
    RegressCache train_cache(cache_bytes, spill("cache-train.ark")),
        cv_cache(cache_bytes, spill("cache-heldout.ark"));
    TargetMedian median;
    MatrixF x;
    auto feed = [&](RegressCache *cache, ProgressLogger *progress,
                    int64 *frames) {
      return [&, cache, progress, frames](const std::string &key,
                                          const MatrixF &f, const MatrixF &t) {
        nnet.Feedforward(f, &x, 0, begin);
        cache->Add(key, x, t);
        *frames += t.rows();
        progress->Update(*frames);
      };
    };
    RegressPass train_pass, cv_pass;
    if (use_cache) {
      if (!spill_dir.empty()) MakeDirectory(spill_dir);
      Timer timer;
      int64 frames = 0;
      ProgressLogger progress("frames through the frozen part", 0);
      auto add_train = feed(&train_cache, &progress, &frames);
      RegressPassCounts c = ForEachRegressUtterance(
          feats, targets, columns, in_dim, opts.length_tolerance, train_skip,
          -1, [&](const std::string &k, const MatrixF &f, const MatrixF &t) {
            median.Add(t);
            add_train(k, f, t);
          });
      train_cache.Finish();
      CheckCounts(c, "training", opts.max_fail_frac);
      if (have_cv) {
        RegressPassCounts h = ForEachRegressUtterance(
            hf, ht, columns, in_dim, opts.length_tolerance, 0, cv_count,
            feed(&cv_cache, &progress, &frames));
        cv_cache.Finish();
        CheckCounts(h, "held-out", opts.max_fail_frac);
      }
      LK_LOG << "Cached " << train_cache.NumFrames() << " training and "
             << cv_cache.NumFrames() << " held-out frames of dim "
             << nnet.DimAt(begin) << " in " << timer.Elapsed() << " s ("
             << (train_cache.MemoryBytes() + cv_cache.MemoryBytes()) / 1048576.0
             << " MB in memory)";
      train_pass = [&](uint32 seed, const std::function<void(
                                        const MatrixF &, const MatrixF &)> &fn) {
        train_cache.ForEach(seed, fn);
      };
      if (have_cv)
        cv_pass = [&](uint32, const std::function<void(const MatrixF &,
                                                       const MatrixF &)> &fn) {
          cv_cache.ForEach(0, fn);
        };
    } else {
      // No cache: every pass reads the tables and runs the frozen part.
      RegressPassCounts c = ForEachRegressUtterance(
          feats, targets, columns, in_dim, opts.length_tolerance, train_skip,
          -1, [&](const std::string &, const MatrixF &, const MatrixF &t) {
            median.Add(t);
          });
      CheckCounts(c, "training", opts.max_fail_frac);
      auto make_pass = [&](const std::string &f, const std::string &t,
                           int32 skip, int32 count, const char *what) {
        return [&, f, t, skip, count, what](
                   uint32, const std::function<void(const MatrixF &,
                                                    const MatrixF &)> &fn) {
          RegressPassCounts pc = ForEachRegressUtterance(
              f, t, columns, in_dim, opts.length_tolerance, skip, count,
              [&](const std::string &, const MatrixF &fe, const MatrixF &ta) {
                nnet.Feedforward(fe, &x, 0, begin);
                fn(x, ta);
              });
          CheckCounts(pc, what, opts.max_fail_frac);
        };
      };
      train_pass = make_pass(feats, targets, train_skip, -1, "training");
      if (have_cv) cv_pass = make_pass(hf, ht, 0, cv_count, "held-out");
    }
    if (!have_cv)
      LK_WARN << "No held-out set (--held-out-utts or --cv-feats): the "
              << "learning rate is never halved";

    VectorF bias;
    median.Get(&bias);
    if (!names.empty() && static_cast<size_t>(bias.size()) != names.size())
      LK_ERR << "The targets have " << bias.size() << " columns but "
             << target_names << " names " << names.size()
             << "; give --target-columns";
    AppendRegressionHead(bias, reg.head_param_stddev, reg.seed + 1, &nnet);
    LK_LOG << "Regression head: " << nnet.DimAt(nnet.NumComponents() - 1)
           << " -> " << nnet.OutputDim() << " (initial bias: the training "
           << "targets' median)";
    TrainMaeNewbob(train_pass, cv_pass, opts, newbob, checkpoint_dir, begin,
                   &nnet);
    nnet.Write(po.GetArg(4), binary);
    LK_LOG << "Wrote the regressor (" << nnet.NumComponents()
           << " components, " << nnet.InputDim() << " -> " << nnet.OutputDim()
           << ") to " << PrintableWxfilename(po.GetArg(4));
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
