// nnetbin/nnet-forward.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <iostream>
#include <memory>

#include "base/log.h"
#include "base/timer.h"
#include "nnet/nnet-int8.h"
#include "nnet/nnet-math.h"
#include "matrix/table-types.h"
#include "nnet/nnet-nnet.h"
#include "nnet/nnet-utils.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  PreferFastBlasKernels(argv);
  try {
    const char *usage =
        "Run a network on features: posteriors, log-posteriors, pseudo\n"
        "log-likelihoods (--prior) or the output of any component\n"
        "(--num-components, e.g. the bottleneck).\n"
        "\n"
        "Usage: nnet-forward [options] <model-rxfilename> "
        "<feature-rspecifier> <output-wspecifier>\n"
        "e.g.: nnet-forward --apply-log=true tiny.nnet ark:feats.ark "
        "ark,t:-\n";
    ParseOptions po(usage);
    bool apply_log = false, no_softmax = false;
    std::string prior_file;
    double prior_scale = 1.0, prior_floor = 1e-10;
    int32 num_components = -1, num_threads = 1;
    po.Register("apply-log", &apply_log, "Output the log of the output");
    po.Register("no-softmax", &no_softmax,
                "Drop a final <Softmax>/<LogSoftmax> (output the logits)");
    po.Register("prior", &prior_file,
                "Vector of class counts or priors (Kaldi vector file); the "
                "output becomes log-posterior - prior-scale * log-prior");
    po.Register("prior-scale", &prior_scale, "Scale of the log-prior");
    po.Register("prior-floor", &prior_floor,
                "Priors below this give a log-likelihood of -1e10");
    po.Register("num-components", &num_components,
                "Use only the first N components (-1: all)");
    bool int8 = false;
    po.Register("int8", &int8,
                "int8 weights (per output channel) and activations (per "
                "frame) in the affine, linear and convolution layers "
                "(AVX-512 VNNI where the CPU has it): faster, not exact");
    po.Register("num-threads", &num_threads,
                "Threads for the network's arithmetic (OpenBLAS itself runs single-threaded)");
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    SetBlasThreads(num_threads);
    Nnet<BaseFloat> nnet;
    nnet.Read(po.GetArg(1));
    if (num_components >= 0) {
      if (num_components == 0 || num_components > nnet.NumComponents())
        LK_ERR << "--num-components=" << num_components << " but the model has "
               << nnet.NumComponents() << " components";
      while (nnet.NumComponents() > num_components)
        nnet.RemoveComponent(nnet.NumComponents() - 1);
    }
    const std::string last =
        nnet.NumComponents() > 0 ? nnet.GetComponent(nnet.NumComponents() - 1).Type() : "";
    if (no_softmax && (last == "<Softmax>" || last == "<LogSoftmax>"))
      nnet.RemoveComponent(nnet.NumComponents() - 1);
    const bool log_output = (last == "<LogSoftmax>") && !no_softmax;
    std::unique_ptr<PdfPrior> prior;
    if (!prior_file.empty()) {
      if (last != "<Softmax>" && last != "<LogSoftmax>")
        LK_ERR << "--prior needs a network ending in <Softmax> or <LogSoftmax>";
      if (no_softmax) LK_ERR << "--prior and --no-softmax do not go together";
      VectorD counts;
      ReadVectorFile(prior_file, &counts);
      prior.reset(new PdfPrior(counts, prior_scale, prior_floor));
      if (prior->Dim() != nnet.OutputDim())
        LK_ERR << "Prior " << prior_file << " has dim " << prior->Dim()
               << ", the network outputs " << nnet.OutputDim();
    }
    std::unique_ptr<Int8Nnet> int8_nnet;
    if (int8) {
      if (num_threads != 1) LK_ERR << "--int8 runs on one thread (--num-threads=1)";
      int8_nnet.reset(new Int8Nnet(&nnet));
      LK_LOG << "int8: " << int8_nnet->NumQuantized() << " layers quantised, "
             << (Int8UsesVnni() ? "AVX-512 VNNI kernel"
                                : "portable kernel (this CPU has no AVX-512 VNNI: "
                                  "slower than float)");
    }
    SequentialBaseFloatMatrixReader reader(po.GetArg(2));
    BaseFloatMatrixWriter writer(po.GetArg(3));
    int64 num_done = 0, num_err = 0, frames = 0;
    MatrixF out;
    double compute_sec = 0.0;
    for (; !reader.Done(); reader.Next()) {
      const std::string &key = reader.Key();
      const MatrixF &feats = reader.Value();
      if (feats.cols() != nnet.InputDim()) {
        LK_WARN << "Utterance " << key << ": features have dim " << feats.cols()
                << ", the model expects " << nnet.InputDim();
        num_err++;
        continue;
      }
      if (!feats.allFinite()) {
        LK_WARN << "Utterance " << key << ": features contain NaN or infinity";
        num_err++;
        continue;
      }
      Timer timer;
      if (int8_nnet)
        int8_nnet->Feedforward(feats, &out, 0, -1);
      else
        nnet.Feedforward(feats, &out);
      compute_sec += timer.Elapsed();
      if (prior) {
        if (!log_output) out = out.array().max(1e-20f).log().matrix();
        prior->SubtractOnLogPost(&out);
      } else if (apply_log && !log_output) {
        out = out.array().max(1e-20f).log().matrix();
      } else if (!apply_log && log_output) {
        out = out.array().exp().matrix();
      }
      // Finite features in, so a NaN or infinity out comes from the model
      // (an overflow in it, or parameters no reader could check): never
      // written as if it were a result.
      if (!out.allFinite())
        LK_ERR << "Utterance " << key << ": the network's output contains "
               << "NaN or infinity (model " << po.GetArg(1)
               << "); expected finite values";
      writer.Write(key, out);
      frames += feats.rows();
      num_done++;
    }
    bool ok = reader.Close();
    ok = writer.Close() && ok;
    LK_LOG << "Forwarded " << num_done << " utterances (" << frames
           << " frames, " << static_cast<int64>(compute_sec > 0 ? frames / compute_sec : 0)
           << " frames/s in the network, " << DescribeBlas() << "), " << num_err
           << " failed";
    return (ok && num_err == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
