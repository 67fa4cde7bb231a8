// nnetbin/nnet-train-frame.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "nnet/nnet-math.h"
#include "nnet/nnet-train.h"
#include "nnet/nnet-trainer-io.h"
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
        "resumes after its last finished epoch.  Data-parallel training runs\n"
        "--one-epoch jobs on parts of the data, averages them (nnet-average)\n"
        "and lets --schedule-step judge the average (steps/train_nnet.sh).\n"
        "\n"
        "Usage: nnet-train-frame [options] <model-in> <feature-rspecifier> "
        "<targets-rspecifier> <model-out>\n"
        "e.g.: nnet-train-frame --cv-feats=ark:feats_cv.ark "
        "--cv-targets=ark:ali_cv.ark --max-iters=2 tiny-init.nnet ark:feats.ark "
        "ark:ali.ark -\n";
    ParseOptions po(usage);
    NnetTrainOptions opts;
    NewbobOptions newbob;
    TrainerIoOptions io;
    opts.Register(&po);
    newbob.Register(&po);
    io.Register(&po, "Held-out targets rspecifier", true);
    std::string target_type = "pdf";
    po.Register("target-type", &target_type,
                "pdf (int32 vectors of class ids) or post (posteriors)");
    po.Read(argc, argv);
    if (po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    newbob.Validate();
    io.Validate();
    if (target_type != "pdf" && target_type != "post")
      LK_ERR << "--target-type must be pdf or post, got " << target_type;
    SetBlasThreads(io.num_threads);
    const bool post = (target_type == "post");
    const std::string feats = po.GetArg(2), targets = po.GetArg(3);
    Nnet<BaseFloat> nnet;
    nnet.Read(po.GetArg(1));
    LK_LOG << "Training with " << opts.ToString() << " " << newbob.ToString()
           << " " << io.ToString() << " (" << DescribeBlas() << ")";
    auto make_train = [&]() { return NewTableFrameSource(feats, targets, post); };
    FrameSourceMaker make_cv;
    if (io.HaveHeldOut())
      make_cv = [&]() {
        return NewTableFrameSource(io.cv_feats, io.cv_targets, post);
      };
    XentEpochObjective objective(make_train, make_cv, opts);
    // The first epoch's progress lines know the total when the features
    // are a script and the targets can be read twice.
    const int64 train_frames =
        io.schedule_step ? 0 : CountScriptTargetFrames(feats, targets, post);
    RunTrainer(io, NewbobSchedule(newbob, opts.learn_rate, train_frames),
               &objective, &nnet);
    nnet.Write(po.GetArg(4), io.binary);
    LK_LOG << "Wrote the trained model to " << po.GetArg(4);
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
