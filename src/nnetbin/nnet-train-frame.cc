// nnetbin/nnet-train-frame.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "nnet/nnet-math.h"
#include "nnet/nnet-train.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  PreferFastBlasKernels(argv);
  try {
    const char *usage =
        "Train a network with frame-level cross-entropy: shuffled minibatch\n"
        "SGD with momentum, epochs over the data read from disk, and the\n"
        "newbob schedule (learning rate halved once the held-out loss stops\n"
        "improving).  Targets are per-frame class ids (ali-to-pdf output) or\n"
        "posteriors (--target-type=post).  With --checkpoint-dir a killed run\n"
        "resumes after its last finished epoch.\n"
        "\n"
        "Usage: nnet-train-frame [options] <model-in> <feature-rspecifier> "
        "<targets-rspecifier> <model-out>\n"
        "e.g.: nnet-train-frame --cv-feats=ark:feats_cv.ark "
        "--cv-targets=ark:ali_cv.ark --max-iters=2 tiny-init.nnet ark:feats.ark "
        "ark:ali.ark -\n";
    ParseOptions po(usage);
    NnetTrainOptions opts;
    NewbobOptions newbob;
    opts.Register(&po);
    newbob.Register(&po);
    std::string cv_feats, cv_targets, target_type = "pdf", checkpoint_dir;
    bool binary = true;
    int32 num_threads = 1;
    po.Register("cv-feats", &cv_feats, "Held-out feature rspecifier");
    po.Register("cv-targets", &cv_targets, "Held-out targets rspecifier");
    po.Register("target-type", &target_type,
                "pdf (int32 vectors of class ids) or post (posteriors)");
    po.Register("checkpoint-dir", &checkpoint_dir,
                "Directory for per-epoch models, state and curve.tsv; an "
                "existing state there is resumed");
    po.Register("binary", &binary, "Write the model in binary");
    po.Register("num-threads", &num_threads,
                "Threads for the network's arithmetic (OpenBLAS itself runs single-threaded)");
    po.Read(argc, argv);
    if (po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    newbob.Validate();
    if (target_type != "pdf" && target_type != "post")
      LK_ERR << "--target-type must be pdf or post, got " << target_type;
    if (cv_feats.empty() != cv_targets.empty())
      LK_ERR << "--cv-feats and --cv-targets go together";
    SetBlasThreads(num_threads);
    const bool post = (target_type == "post");
    const std::string feats = po.GetArg(2), targets = po.GetArg(3);
    Nnet<BaseFloat> nnet;
    nnet.Read(po.GetArg(1));
    LK_LOG << "Training with " << opts.ToString() << " " << newbob.ToString()
           << " --num-threads=" << num_threads << " (" << DescribeBlas() << ")";
    auto make_train = [&]() { return NewTableFrameSource(feats, targets, post); };
    std::function<std::unique_ptr<FrameSource>()> make_cv;
    if (!cv_feats.empty())
      make_cv = [&]() { return NewTableFrameSource(cv_feats, cv_targets, post); };
    // The first epoch's progress lines know the total when the features
    // are a script and the targets can be read twice.
    const int64 train_frames = CountScriptTargetFrames(feats, targets, post);
    TrainNewbob(make_train, make_cv, opts, newbob, checkpoint_dir, &nnet,
                train_frames);
    nnet.Write(po.GetArg(4), binary);
    LK_LOG << "Wrote the trained model to " << po.GetArg(4);
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
