// seqbin/nnet-train-smbr.cc (also installed as nnet-train-sbmr)
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cstring>
#include <iostream>

#include "base/log.h"
#include "hmm/alignment-utils.h"
#include "matrix/table-types.h"
#include "nnet/nnet-math.h"
#include "nnet/nnet-trainer-io.h"
#include "seq/smbr-train.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  PreferFastBlasKernels(argv);
  try {
    const char *slash = std::strrchr(argv[0], '/');
    const std::string name = slash ? slash + 1 : argv[0];
    const std::string usage =
        "Sequence-train a network (started from its cross-entropy model) with\n"
        "lattice-free state-level minimum Bayes risk: the expected frame\n"
        "accuracy over all paths of a denominator HMM made of a phone n-gram\n"
        "(estimated from <phones-rspecifier>, ali-to-phones output) and the\n"
        "transition model's HMMs; one SGD step per utterance.  Targets are pdf\n"
        "alignments (ali-to-pdf output).  With --cross-validate only the\n"
        "objective and frame accuracy of <model-in> are computed.  With\n"
        "--checkpoint-dir a killed run resumes after its last finished epoch.\n"
        "Data-parallel training runs --one-epoch jobs on parts of the data\n"
        "and averages them (steps/train_nnet_smbr.sh).\n"
        "\n"
        "Usage: " + name + " [options] <transition-model> <phones-rspecifier> "
        "<model-in> <feature-rspecifier> <pdf-ali-rspecifier> [<model-out>]\n"
        "e.g.: " + name + " --cv-feats=ark:feats_cv.ark "
        "--cv-targets=ark:ali_cv.ark --num-iters=2 --learn-rate=0.001 "
        "../seq/trans.mdl ark:../seq/phones.txt tiny.nnet ark:feats.ark "
        "ark:ali.ark /tmp/smbr.nnet\n";
    ParseOptions po(usage.c_str());
    SmbrTrainOptions opts;
    PhoneLmOptions lm_opts;
    DenGraphOptions graph_opts;
    opts.Register(&po);
    lm_opts.Register(&po);
    graph_opts.Register(&po);
    TrainerIoOptions io;
    io.Register(&po, "Held-out pdf alignments", true);
    std::string counts_file;
    bool cross_validate = false, merge_phones = true;
    po.Register("class-frame-counts", &counts_file,
                "Vector of pdf counts for the prior (default: counted from "
                "<pdf-ali-rspecifier>)");
    po.Register("merge-equivalent-phones", &merge_phones,
                "Treat phones with the same HMM and pdfs (word-position "
                "variants) as one token of the phone n-gram");
    po.Register("cross-validate", &cross_validate,
                "Only evaluate <model-in> on the data (no <model-out>)");
    po.Read(argc, argv);
    if (po.NumArgs() != (cross_validate ? 5 : 6)) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    lm_opts.Validate();
    graph_opts.Validate();
    io.Validate();
    if (cross_validate && (io.one_epoch || io.schedule_step))
      LK_ERR << "--cross-validate only evaluates: no --one-epoch or "
             << "--schedule-step";
    SetBlasThreads(io.num_threads);
    const std::string feats = po.GetArg(4), targets = po.GetArg(5);
    TransitionModel trans_model;
    ReadTransitionModel(po.GetArg(1), &trans_model);
    Nnet<BaseFloat> nnet;
    nnet.Read(po.GetArg(3));
    PhoneLm lm;
    std::vector<int32> phone_map;
    if (merge_phones) PdfEquivalentPhoneMap(trans_model, &phone_map);
    EstimatePhoneLmFromTable(po.GetArg(2), phone_map, lm_opts, &lm);
    VectorD counts;
    if (!counts_file.empty()) ReadVectorFile(counts_file, &counts);
    else CountPdfs(targets, trans_model.NumPdfs(), &counts);
    SmbrSetup setup;
    InitSmbrSetup(trans_model, lm, graph_opts, counts, opts, &setup);
    if (!cross_validate && !io.schedule_step)
      setup.train_frames = CountScriptTargetFrames(feats, targets);
    auto make_train = [&]() { return NewTableFrameSource(feats, targets, false); };
    if (cross_validate) {
      std::unique_ptr<FrameSource> src = make_train();
      SmbrEpochResult r = RunSmbrEpoch(src.get(), false, opts, setup, 0.0, 0, &nnet);
      LK_LOG << "Cross-validation: sMBR objective " << 100 * r.Accuracy()
             << "% (" << r.objective << " of " << r.num_scored
             << " scored frames), frame accuracy " << 100 * r.xent.Accuracy()
             << "% over " << r.xent.num_frames << " frames, " << r.num_done
             << " utterances done, " << r.num_failed << " failed";
      return 0;
    }
    LK_LOG << "Training with " << opts.ToString() << " " << lm_opts.ToString()
           << " " << io.ToString() << " (" << DescribeBlas() << ")";
    FrameSourceMaker make_cv;
    if (io.HaveHeldOut())
      make_cv = [&]() {
        return NewTableFrameSource(io.cv_feats, io.cv_targets, false);
      };
    SmbrEpochObjective objective(make_train, make_cv, opts, setup);
    RunTrainer(io,
               ConstantSchedule(opts.num_iters, opts.learn_rate,
                                setup.train_frames),
               &objective, &nnet);
    nnet.Write(po.GetArg(6), io.binary);
    LK_LOG << "Wrote the trained model to " << po.GetArg(6);
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
