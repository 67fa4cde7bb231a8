// hmmbin/ali-to-phones.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "hmm/alignment-utils.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Convert alignments to phone sequences, per-frame phones, or a CTM\n"
        "file (<utt> 1 <start-seconds> <duration-seconds> <phone-id>).\n"
        "\n"
        "Usage: ali-to-phones [options] <model> <alignments-rspecifier> "
        "<phone-transcript-wspecifier|ctm-wxfilename>\n"
        "e.g.: ali-to-phones --ctm-output 1.mdl ark:ali_1.ark -\n";
    ParseOptions po(usage);
    bool per_frame = false, ctm_output = false;
    float frame_shift = 0.01f;
    po.Register("per-frame", &per_frame, "Write one phone per frame");
    po.Register("ctm-output", &ctm_output,
                "Write a CTM file instead of a phone table");
    po.Register("frame-shift", &frame_shift,
                "Frame shift in seconds, for --ctm-output");
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    if (per_frame && ctm_output)
      LK_ERR << "--per-frame and --ctm-output cannot be used together";
    if (!(frame_shift > 0.0f))
      LK_ERR << "--frame-shift must be positive, got " << frame_shift;
    TransitionModel trans_model;
    ReadTransitionModel(po.GetArg(1), &trans_model);
    SequentialInt32VectorReader reader(po.GetArg(2));
    std::unique_ptr<Int32VectorWriter> writer;
    std::unique_ptr<Output> ctm;
    if (ctm_output)
      ctm.reset(new Output(po.GetArg(3), false, false));
    else
      writer.reset(new Int32VectorWriter(po.GetArg(3)));
    int64 num_done = 0, num_err = 0;
    for (; !reader.Done(); reader.Next()) {
      const std::string &key = reader.Key();
      const std::vector<int32> &ali = reader.Value();
      std::string error;
      std::vector<std::pair<int32, int32>> phones;
      if (!CheckAlignment(trans_model, ali, &error)) {
        LK_WARN << "Skipping utterance " << key << ": " << error;
        ++num_err;
        continue;
      }
      if (!AlignmentToPhones(trans_model, ali, &phones)) {
        // As in Kaldi: a partial phone at the end is kept, with a warning.
        LK_WARN << "Alignment of utterance " << key
                << " does not split into whole phones";
      }
      if (ctm_output) {
        // Accumulated in float, as Kaldi does, so the times print alike.
        float start = 0.0f;
        for (const auto &p : phones) {
          ctm->Stream() << key << " 1 " << start << " "
                        << frame_shift * p.second << " " << p.first << "\n";
          start += frame_shift * p.second;
        }
      } else {
        std::vector<int32> out;
        for (const auto &p : phones) {
          if (per_frame)
            out.insert(out.end(), p.second, p.first);
          else
            out.push_back(p.first);
        }
        writer->Write(key, out);
      }
      ++num_done;
    }
    bool ok = reader.Close();
    if (writer) ok = writer->Close() && ok;
    if (ctm) ok = ctm->Close() && ok;
    LK_LOG << "Done " << num_done << " utterances, failed for " << num_err;
    return (ok && num_done > 0 && num_err == 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
