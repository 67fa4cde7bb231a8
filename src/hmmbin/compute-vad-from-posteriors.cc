// hmmbin/compute-vad-from-posteriors.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "base/log.h"
#include "feat/voice-activity-detection.h"
#include "hmm/alignment-utils.h"
#include "hmm/transition-model.h"
#include "matrix/table-types.h"
#include "util/parse-options.h"
#include "util/text-utils.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Model-based voice activity detection: reads an acoustic model's\n"
        "per-frame pdf posteriors (nnet-forward's softmax output, frames x\n"
        "pdfs) and writes, per utterance, a vector with 1 for each voiced\n"
        "frame and 0 where the posterior mass on the silence phones' pdfs,\n"
        "averaged over --window frames, reaches --silence-threshold (the\n"
        "same format as compute-vad's, for bsc-postprocess --vad-rspecifier).\n"
        "The silence pdfs are those of the transition model used only by\n"
        "--silence-phones.  Unlike an energy threshold it does not open the\n"
        "mouth for noise, breaths or a loud room.\n"
        "\n"
        "Usage: compute-vad-from-posteriors [options] <trans-model> "
        "<posteriors-rspecifier> <vad-wspecifier>\n"
        "e.g.: compute-vad-from-posteriors --silence-phones=1 gmm/1.mdl "
        "ark,t:vad/post_gmm1.txt ark,t:-\n"
        "In a recipe: nnet-forward exp/dnn/final.nnet scp:data/test/feats.scp "
        "ark:- | compute-vad-from-posteriors\n"
        "  --silence-phones=$(cat data/lang/phones/silence.csl) "
        "exp/tri3_ali/final.mdl ark:- ark:vad.ark\n";
    ParseOptions po(usage);
    VadPosteriorOptions opts;
    opts.Register(&po);
    std::string silence_phones_str, silence_wspecifier;
    po.Register("silence-phones", &silence_phones_str,
                "Colon-separated integer ids of the silence phones (e.g. "
                "data/lang/phones/silence.csl); required");
    po.Register("silence-wspecifier", &silence_wspecifier,
                "If set, also write the averaged silence mass per frame");
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    std::vector<int32> silence_phones;
    if (!SplitStringToIntegers(silence_phones_str, ":", true, &silence_phones) ||
        std::any_of(silence_phones.begin(), silence_phones.end(),
                    [](int32 p) { return p <= 0; }))
      LK_ERR << "--silence-phones expects colon-separated phone ids such "
             << "as 1:2:3, got '" << silence_phones_str << "'";
    if (silence_phones.empty())
      LK_ERR << "give --silence-phones (e.g. $(cat data/lang/phones/silence.csl))";
    TransitionModel trans_model;
    ReadTransitionModel(po.GetArg(1), &trans_model);
    int32 num_shared = 0;
    const std::vector<bool> is_sil =
        SilencePdfs(trans_model, silence_phones, &num_shared);
    int32 num_sil = 0;
    for (bool b : is_sil) num_sil += b;
    if (num_sil == 0)
      LK_ERR << "no pdf of " << po.GetArg(1) << " belongs to the silence "
             << "phones " << silence_phones_str << " alone";
    LK_LOG << num_sil << " of " << is_sil.size() << " pdfs are silence";
    if (num_shared > 0)
      LK_WARN << num_shared << " pdfs are shared by silence and other phones; "
              << "they count as speech";

    SequentialBaseFloatMatrixReader reader(po.GetArg(2));
    BaseFloatVectorWriter writer(po.GetArg(3));
    BaseFloatVectorWriter silence_writer;
    if (!silence_wspecifier.empty() && !silence_writer.Open(silence_wspecifier))
      LK_ERR << "cannot open --silence-wspecifier " << silence_wspecifier;
    int64 num_done = 0, num_err = 0;
    double tot_length = 0.0, tot_voiced = 0.0;
    VectorF voiced, silence;
    for (; !reader.Done(); reader.Next()) {
      const std::string key = reader.Key();
      const MatrixF &post = reader.Value();
      if (post.rows() == 0) {
        LK_WARN << "utterance " << key << ": no frames";
        num_err++;
        continue;
      }
      try {
        ComputeVadPosteriors(opts, post, is_sil, &voiced, &silence);
      } catch (const Error &e) {
        LK_WARN << "utterance " << key << " of " << po.GetArg(2) << ": "
                << e.message();
        num_err++;
        continue;
      }
      tot_voiced += voiced.cast<double>().sum();
      tot_length += voiced.size();
      writer.Write(key, voiced);
      if (silence_writer.IsOpen()) silence_writer.Write(key, silence);
      num_done++;
    }
    bool ok = reader.Close() && writer.Close();
    if (silence_writer.IsOpen()) ok = silence_writer.Close() && ok;
    LK_LOG << "Done " << num_done << " utterances, " << num_err << " failed";
    if (tot_length > 0)
      LK_LOG << "Proportion of voiced frames was " << (tot_voiced / tot_length)
             << " over " << tot_length << " frames.";
    return (ok && num_err == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
