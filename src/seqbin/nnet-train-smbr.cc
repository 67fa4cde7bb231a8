// seqbin/nnet-train-smbr.cc (also installed as nnet-train-sbmr)
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cstring>
#include <iostream>

#include "base/log.h"
#include "hmm/alignment-utils.h"
#include "matrix/table-types.h"
#include "nnet/nnet-math.h"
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
    std::string cv_feats, cv_targets, checkpoint_dir, counts_file;
    bool binary = true, cross_validate = false, merge_phones = true;
    int32 num_threads = 1;
    po.Register("cv-feats", &cv_feats, "Held-out feature rspecifier");
    po.Register("cv-targets", &cv_targets, "Held-out pdf alignments");
    po.Register("class-frame-counts", &counts_file,
                "Vector of pdf counts for the prior (default: counted from "
                "<pdf-ali-rspecifier>)");
    po.Register("merge-equivalent-phones", &merge_phones,
                "Treat phones with the same HMM and pdfs (word-position "
                "variants) as one token of the phone n-gram");
    po.Register("cross-validate", &cross_validate,
                "Only evaluate <model-in> on the data (no <model-out>)");
    po.Register("checkpoint-dir", &checkpoint_dir,
                "Directory for per-epoch models, state and curve.tsv; an "
                "existing state there is resumed");
    po.Register("binary", &binary, "Write the model in binary");
    po.Register("num-threads", &num_threads,
                "Threads for the network's arithmetic (OpenBLAS itself runs single-threaded)");
    po.Read(argc, argv);
    if (po.NumArgs() != (cross_validate ? 5 : 6)) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    lm_opts.Validate();
    graph_opts.Validate();
    if (cv_feats.empty() != cv_targets.empty())
      LK_ERR << "--cv-feats and --cv-targets go together";
    SetBlasThreads(num_threads);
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
    if (!cross_validate)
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
           << " --num-threads=" << num_threads << " (" << DescribeBlas() << ")";
    std::function<std::unique_ptr<FrameSource>()> make_cv;
    if (!cv_feats.empty())
      make_cv = [&]() { return NewTableFrameSource(cv_feats, cv_targets, false); };
    TrainSmbr(make_train, make_cv, opts, setup, checkpoint_dir, &nnet);
    nnet.Write(po.GetArg(6), binary);
    LK_LOG << "Wrote the trained model to " << po.GetArg(6);
    return 0;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
