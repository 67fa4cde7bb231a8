// nnetbin/nnet-regress.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <algorithm>
#include <iostream>
#include <string>

#include "base/log.h"
#include "nnet/nnet-math.h"
#include "nnet/nnet-regress.h"
#include "nnet/nnet-trainer-io.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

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
        "trains every layer: the baseline; --context=-8,-4,0,4,8 shows the\n"
        "head the bottleneck of those frames, --head-hidden-dim=N puts a\n"
        "SELU layer in it).  The frozen part's outputs are\n"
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
    RegressDataOptions data_opts;
    data_opts.Register(&po);
    TrainerIoOptions io;
    io.Register(&po, "Held-out BSC targets rspecifier", false);
    std::string target_columns, target_names;
    po.Register("target-columns", &target_columns,
                "Target columns to learn: a names file (one per line), or a "
                "comma-separated list of names or 0-based indices (a:b "
                "inclusive); empty: all");
    po.Register("target-names", &target_names,
                "Names of the target matrices' columns, one per line (e.g. "
                "conf/bsc_names_51.txt), for names in --target-columns");
    std::string frame_weight_columns;
    po.Register("frame-weight-columns", &frame_weight_columns,
                "Target columns whose gradients --frame-weights scales, as "
                "names or indices among the learned columns (e.g. "
                "mouthClose,mouthPressLeft); empty: all");
    po.Read(argc, argv);
    if (po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    reg.Validate();
    opts.Validate();
    newbob.Validate();
    io.Validate();
    data_opts.cv_feats = io.cv_feats;
    data_opts.cv_targets = io.cv_targets;
    data_opts.Validate();
    SetBlasThreads(io.num_threads);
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
    const int32 head_begin = nnet.NumComponents(),
                head_end = head_begin + (reg.head_hidden_dim > 0 ? 2 : 0);
    LK_LOG << "Training components " << begin << ".." << head_end
           << " (the head is component "
           << (head_end > head_begin ? std::to_string(head_begin) + ".." : "")
           << head_end << ") on the output of components 0.." << begin - 1
           << ", dim " << nnet.DimAt(begin);
    LK_LOG << "Options: " << reg.ToString() << " " << opts.ToString() << " "
           << newbob.ToString() << " " << data_opts.ToString() << " "
           << io.ToString() << " ("
           << DescribeBlas() << ")";

    RegressDataSets data(data_opts, opts, feats, targets, columns,
                         io.checkpoint_dir, nnet, begin);
    if (!data.HaveHeldOut())
      LK_WARN << "No held-out set (--held-out-utts or --cv-feats): the "
              << "learning rate is never halved";

    VectorF bias;
    data.GetTargetMedian(&bias);
    if (!names.empty() && static_cast<size_t>(bias.size()) != names.size())
      LK_ERR << "The targets have " << bias.size() << " columns but "
             << target_names << " names " << names.size()
             << "; give --target-columns";
    if (reg.head_hidden_dim > 0)
      AppendHeadHiddenLayer(reg.head_hidden_dim, reg.seed + 2, &nnet);
    AppendRegressionHead(bias, reg.head_param_stddev, reg.seed + 1, &nnet);
    if (!frame_weight_columns.empty()) {
      if (data_opts.frame_weights.empty())
        LK_ERR << "--frame-weight-columns needs --frame-weights";
      opts.weighted_columns =
          ResolveWeightedColumns(frame_weight_columns, names, bias.size());
      LK_LOG << "Frame weights scale " << opts.weighted_columns.size()
             << " of " << bias.size() << " columns (" << frame_weight_columns
             << ")";
    }
    LK_LOG << "Regression head: " << nnet.DimAt(head_begin) << " -> "
           << (reg.head_hidden_dim > 0
                   ? std::to_string(reg.head_hidden_dim) + " (SELU) -> "
                   : "")
           << nnet.OutputDim() << " (initial bias: the training "
           << "targets' median)";
    MaeEpochObjective objective(data.Train(), data.HeldOut(), opts, begin);
    RunTrainer(io, NewbobSchedule(newbob, opts.learn_rate, data.TrainFrames()),
               &objective, &nnet);
    nnet.Write(po.GetArg(4), io.binary);
    LK_LOG << "Wrote the regressor (" << nnet.NumComponents()
           << " components, " << nnet.InputDim() << " -> " << nnet.OutputDim()
           << ") to " << PrintableWxfilename(po.GetArg(4));
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
