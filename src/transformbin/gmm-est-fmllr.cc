// transformbin/gmm-est-fmllr.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "gmm/am-diag-gmm.h"
#include "matrix/table-types.h"
#include "transform/fmllr-diag-gmm.h"
#include "transform/transform-common.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Estimate fMLLR transforms (D x (D + 1), applied by transform-feats)\n"
        "from alignments: per speaker with --spk2utt, otherwise per\n"
        "utterance.  Fewer than --fmllr-min-count frames: the identity\n"
        "[I 0] is written, with a warning.  Features already transformed by\n"
        "an earlier fMLLR may be given; compose the result with the earlier\n"
        "transform (compose-transforms --b-is-affine=true new old).\n"
        "\n"
        "Usage: gmm-est-fmllr [options] <model-in> <features-rspecifier> "
        "<alignments-rspecifier> <transform-wspecifier>\n"
        "e.g.: gmm-est-fmllr --spk2utt=ark:transform/transform_spk2utt "
        "transform/transform_2.mdl ark:transform/transform_feats.ark "
        "ark:transform/transform_ali.ark ark:/tmp/trans.ark\n";
    ParseOptions po(usage);
    std::string spk2utt_rspecifier;
    float max_fail_frac = 0.0f;
    FmllrOptions fmllr_opts;
    SilenceWeightOptions sil;
    po.Register("spk2utt", &spk2utt_rspecifier,
                "rspecifier for the speaker to utterances map (per-speaker "
                "transforms)");
    po.Register("max-fail-frac", &max_fail_frac,
                "Exit with success if at most this fraction of utterances "
                "failed");
    fmllr_opts.Register(&po);
    sil.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    fmllr_opts.Validate();
    sil.Validate();
    const std::set<int32> sil_phones = sil.PhoneSet();
    TransitionModel trans_model;
    AmDiagGmm am;
    ReadGmmModel(po.GetArg(1), &trans_model, &am);
    const int32 dim = am.Dim();
    const std::string feats_rspec = po.GetArg(2);
    RandomAccessInt32VectorReader alignment_reader(po.GetArg(3));
    BaseFloatMatrixWriter writer(po.GetArg(4));

    int64 num_utts = 0, num_err = 0, num_spk = 0, num_identity = 0;
    double tot_impr = 0.0, tot_frames = 0.0;
    std::vector<PdfFrames> groups;
    // Adds one utterance to accs and its (weighted) frames to *frames; a
    // failed utterance is warned about and counted.
    auto accumulate = [&](const std::string &utt, const MatrixF &feats,
                          FmllrDiagGmmAccs *accs, double *frames) {
      if (feats.cols() != dim)
        LK_ERR << "Features for utterance " << utt << " in " << feats_rspec
               << " have dimension " << feats.cols() << ", the model expects "
               << dim;
      if (!alignment_reader.HasKey(utt)) {
        LK_WARN << "No alignment for utterance " << utt;
        ++num_err;
        return;
      }
      std::string error;
      if (!GroupFramesByPdf(trans_model, feats, alignment_reader.Value(utt),
                            sil_phones, sil.silence_weight, &groups, &error)) {
        LK_WARN << "Skipping utterance " << utt << ": " << error;
        ++num_err;
        return;
      }
      for (const PdfFrames &g : groups) {
        accs->AccumulateFromGmm(am.GetPdf(g.pdf), g.feats, &g.weights);
        *frames += g.weights.cast<double>().sum();
      }
      ++num_utts;
    };
    // Estimates and writes the transform of one speaker (or utterance).
    auto estimate = [&](const std::string &key, const FmllrDiagGmmAccs &accs,
                        double frames) {
      MatrixD w = MatrixD::Zero(dim, dim + 1);
      w.leftCols(dim).setIdentity();
      double impr = 0.0;
      bool updated;
      try {
        updated = accs.Update(fmllr_opts, &w, &impr, nullptr);
      } catch (const Error &e) {
        LK_WARN << "Speaker " << key << ": " << e.message()
                << "; no transform written";
        ++num_err;
        return;
      }
      if (!updated) {
        LK_WARN << "Speaker " << key << ": " << frames
                << " frames, not more than --fmllr-min-count="
                << fmllr_opts.min_count << "; writing the identity [I 0]";
        ++num_identity;
      } else {
        LK_LOG << "Speaker " << key << ": " << frames
               << " frames, objective improvement "
               << impr / accs.beta() << " per frame";
      }
      tot_impr += impr;
      tot_frames += frames;
      writer.Write(key, w.cast<float>());
      ++num_spk;
    };

    bool ok = true;
    if (!spk2utt_rspecifier.empty()) {
      SequentialTokenVectorReader spk2utt(spk2utt_rspecifier);
      RandomAccessBaseFloatMatrixReader feature_reader(feats_rspec);
      for (; !spk2utt.Done(); spk2utt.Next()) {
        FmllrDiagGmmAccs accs(dim);
        double frames = 0.0;
        for (const std::string &utt : spk2utt.Value()) {
          if (!feature_reader.HasKey(utt)) {
            LK_WARN << "No features for utterance " << utt << " in "
                    << feats_rspec;
            ++num_err;
            continue;
          }
          accumulate(utt, feature_reader.Value(utt), &accs, &frames);
        }
        estimate(spk2utt.Key(), accs, frames);
      }
      ok = spk2utt.Close();
    } else {
      SequentialBaseFloatMatrixReader feature_reader(feats_rspec);
      for (; !feature_reader.Done(); feature_reader.Next()) {
        FmllrDiagGmmAccs accs(dim);
        double frames = 0.0;
        const int64 before = num_err;
        accumulate(feature_reader.Key(), feature_reader.Value(), &accs,
                   &frames);
        if (num_err == before) estimate(feature_reader.Key(), accs, frames);
      }
      ok = feature_reader.Close();
    }
    ok = writer.Close() && ok;
    LK_LOG << "Done " << num_utts << " utterances, " << num_err
           << " with errors; " << num_spk << " transforms, " << num_identity
           << " of them the identity (too few frames).";
    LK_LOG << "Overall fMLLR objective improvement "
           << (tot_frames > 0 ? tot_impr / tot_frames : 0.0)
           << " per frame over " << tot_frames << " frames.";
    const int64 total = num_utts + num_err;
    return (ok && num_spk > 0 && num_err <= max_fail_frac * total) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
