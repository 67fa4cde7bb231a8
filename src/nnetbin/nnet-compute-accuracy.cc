// nnetbin/nnet-compute-accuracy.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cstdio>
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
        "Frame accuracy and cross-entropy of a network against alignments\n"
        "(per-frame class ids) or posteriors; prints one line on stdout:\n"
        "frames, correct, accuracy in percent, average cross-entropy.\n"
        "\n"
        "Usage: nnet-compute-accuracy [options] <model-rxfilename> "
        "<feature-rspecifier> <targets-rspecifier>\n"
        "e.g.: nnet-compute-accuracy tiny.nnet ark:feats_cv.ark "
        "ark:ali_cv.ark\n";
    ParseOptions po(usage);
    NnetTrainOptions opts;
    std::string target_type = "pdf";
    int32 num_threads = 1;
    po.Register("target-type", &target_type,
                "pdf (int32 vectors of class ids) or post (posteriors)");
    po.Register("length-tolerance", &opts.length_tolerance,
                "Allowed difference in frames between features and targets");
    po.Register("max-fail-frac", &opts.max_fail_frac,
                "Fraction of utterances allowed to fail");
    po.Register("num-threads", &num_threads,
                "Threads for the network's arithmetic (OpenBLAS itself runs single-threaded)");
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    if (target_type != "pdf" && target_type != "post")
      LK_ERR << "--target-type must be pdf or post, got " << target_type;
    SetBlasThreads(num_threads);
    Nnet<BaseFloat> nnet;
    nnet.Read(po.GetArg(1));
    std::unique_ptr<FrameSource> src =
        NewTableFrameSource(po.GetArg(2), po.GetArg(3), target_type == "post");
    EpochResult r = RunXentEpoch(src.get(), false, opts, 0.0, 0, 0, &nnet);
    std::printf("frames %lld correct %lld accuracy %.2f xent %.4f\n",
                static_cast<long long>(r.stats.num_frames),
                static_cast<long long>(r.stats.correct),
                100.0 * r.stats.Accuracy(), r.stats.AvgLoss());
    if (std::fflush(stdout) != 0) LK_ERR << "Writing to standard output failed";
    LK_LOG << "Evaluated " << r.num_done << " utterances (" << r.num_failed
           << " failed): frame accuracy " << 100.0 * r.stats.Accuracy() << "%";
    return r.num_failed == 0 ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
