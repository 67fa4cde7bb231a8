// evalbin/bsc-eval-lips.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>
#include <map>

#include "avsynth/viseme-trajectory.h"
#include "base/log.h"
#include "bsc/bsc-names.h"
#include "face/blendshape-model.h"
#include "eval/lip-eval.h"
#include "matrix/table-types.h"
#include "util/table-types.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Score predicted blendshape coefficients on the lips of a face model:\n"
        "both archives are evaluated on the mesh and compared.  Prints on stdout\n"
        "  lip-vertex-error-mm  mean over frames of the largest distance between\n"
        "                       reference and predicted lip vertices\n"
        "  mouth-opening-corr   Pearson correlation of the mouth openings\n"
        "and, given a phone CTM, the share of frames with closed lips (opening\n"
        "below --closed-mm) in the middle of bilabials (--bilabials) and in\n"
        "pauses (--pause-phones) of at least --min-pause seconds, and the share\n"
        "with lips apart (opening of at least --open-mm) in the middle of vowels\n"
        "(--vowels), for the prediction and for the reference.  Closure alone is\n"
        "had by a mouth that never opens: read the two together.  With\n"
        "--vad-rspecifier (compute-vad at the BSC rate; for recordings without\n"
        "phone times) the pauses are the unvoiced runs of at least --min-pause,\n"
        "and speech-opening is the share of voiced frames with lips apart; give\n"
        "the prediction as its own reference when there is no truth.\n"
        "Columns are matched by name; by default only the predicted shapes are\n"
        "taken from the reference (--ref-all-shapes=true keeps all of them), so\n"
        "shapes audio cannot predict (blinks, brows) do not count against it.\n"
        "\n"
        "Usage: bsc-eval-lips [options] <model> <ref-bsc-rspecifier> <pred-bsc-rspecifier> [<phones-ctm>]\n"
        "e.g.: bsc-eval-lips --names=arkit51_names.txt subject.mdl ark:bsc_true.ark ark:bsc_true.ark\n";
    ParseOptions po(usage);
    LipEvalOptions opts;
    opts.Register(&po);
    std::string names_file, ref_names_file, pred_names_file, per_utt_wspecifier, vad_rspecifier,
        opening_wspecifier;
    double max_fail_frac = 0.0;
    po.Register("names", &names_file, "Names file of both archives' columns (or --ref-names and --pred-names)");
    po.Register("ref-names", &ref_names_file, "Names file of the reference's columns");
    po.Register("pred-names", &pred_names_file, "Names file of the prediction's columns");
    po.Register("vad-rspecifier", &vad_rspecifier,
                "Voice activity per utterance (compute-vad at the BSC rate): pauses and speech frames");
    po.Register("max-fail-frac", &max_fail_frac, "Exit 0 if at most this fraction of the keys failed");
    po.Register("opening-wspecifier", &opening_wspecifier,
                "Per-frame mouth opening of the prediction in mm, a vector per utterance "
                "(e.g. ark,t:opening.txt: which frames a set of labels closes)");
    po.Register("per-utt-wspecifier", &per_utt_wspecifier,
                "Table of each utterance's lip vertex error, e.g. ark,t:lve.txt (for compute-mann-whitney)");
    po.Read(argc, argv);
    if (po.NumArgs() != 3 && po.NumArgs() != 4) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    if (!(max_fail_frac >= 0 && max_fail_frac <= 1))
      LK_ERR << "--max-fail-frac must be in [0, 1], got " << max_fail_frac;
    if (names_file.empty() && (ref_names_file.empty() || pred_names_file.empty()))
      LK_ERR << "give --names, or both --ref-names and --pred-names";
    BscNames ref_names = BscNames::Read(names_file.empty() ? ref_names_file : names_file);
    BscNames pred_names = BscNames::Read(names_file.empty() ? pred_names_file : names_file);
    BlendshapeModel model;
    ReadBlendshapeModel(po.GetArg(1), &model);
    LipEvaluator eval(opts, model, po.GetArg(1), ref_names, pred_names);
    LK_LOG << "Scoring " << eval.NumLipVertices() << " lip vertices of " << model.NumVertices()
           << "; " << eval.NumMatchedShapes() << " predicted shapes";
    const bool with_phones = po.NumArgs() == 4, with_vad = !vad_rspecifier.empty();
    std::map<std::string, std::vector<PhoneSegment>> ctm;
    if (with_phones) ReadPhoneCtm(po.GetArg(4), &ctm);
    SequentialBaseFloatMatrixReader pred_reader(po.GetArg(3));
    RandomAccessBaseFloatMatrixReader ref_reader(po.GetArg(2));
    RandomAccessBaseFloatVectorReader vad_reader;
    if (with_vad && !vad_reader.Open(vad_rspecifier))
      LK_ERR << "cannot open --vad-rspecifier " << vad_rspecifier;
    DoubleWriter per_utt;
    if (!per_utt_wspecifier.empty() && !per_utt.Open(per_utt_wspecifier))
      LK_ERR << "cannot open " << per_utt_wspecifier;
    BaseFloatVectorWriter opening_writer;
    if (!opening_wspecifier.empty() && !opening_writer.Open(opening_wspecifier))
      LK_ERR << "cannot open " << opening_wspecifier;
    VectorF opening;
    int64 num_done = 0, num_fail = 0;
    for (; !pred_reader.Done(); pred_reader.Next()) {
      const std::string key = pred_reader.Key();
      try {
        if (!ref_reader.HasKey(key)) LK_ERR << "no reference in " << po.GetArg(2);
        const std::vector<PhoneSegment> *phones = nullptr;
        if (with_phones) {
          auto it = ctm.find(key);
          if (it == ctm.end()) LK_ERR << "no phones in " << po.GetArg(4);
          phones = &it->second;
        }
        const VectorF *voiced = nullptr;
        if (with_vad) {
          if (!vad_reader.HasKey(key)) LK_ERR << "no voice activity in " << vad_rspecifier;
          voiced = &vad_reader.Value(key);
        }
        double lve = eval.Add(ref_reader.Value(key), pred_reader.Value(), phones, voiced,
                              opening_writer.IsOpen() ? &opening : nullptr);
        if (per_utt.IsOpen()) per_utt.Write(key, lve);
        if (opening_writer.IsOpen()) opening_writer.Write(key, opening);
        ++num_done;
      } catch (const Error &e) {
        LK_WARN << "utterance " << key << ": " << e.message();
        ++num_fail;
      }
    }
    eval.WriteSummary(with_phones, with_vad, std::cout);
    LK_LOG << "Scored " << num_done << " utterances (" << eval.Totals().frames << " frames), " << num_fail
           << " failed";
    int64 total = num_done + num_fail;
    bool ok = num_done > 0 && num_fail <= max_fail_frac * total;
    if (per_utt.IsOpen()) ok = per_utt.Close() && ok;
    if (opening_writer.IsOpen()) ok = opening_writer.Close() && ok;
    return ok ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
