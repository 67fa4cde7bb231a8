// hmmbin/ali-resample.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "hmm/alignment-utils.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Resample per-frame alignments (transition-ids, pdfs or phones) to\n"
        "another frame rate, e.g. 100 fps senones to 60 fps video frames.\n"
        "Frame i at rate r covers [i/r, (i+1)/r) seconds; each output frame\n"
        "takes the input frame containing its centre time, and the output has\n"
        "one frame per centre before the end of the input.\n"
        "\n"
        "Usage: ali-resample [options] <ali-rspecifier> <ali-wspecifier>\n"
        "e.g.: ali-resample --input-frame-rate=100 --output-frame-rate=60 "
        "ark:ali_1.ark ark,t:-\n";
    ParseOptions po(usage);
    double in_rate = 100.0, out_rate = 60.0;
    po.Register("input-frame-rate", &in_rate,
                "Frame rate of the input, frames per second");
    po.Register("output-frame-rate", &out_rate,
                "Frame rate of the output, frames per second");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    if (!(in_rate > 0.0) || !(out_rate > 0.0))
      LK_ERR << "Frame rates must be positive, got --input-frame-rate="
             << in_rate << " --output-frame-rate=" << out_rate;
    SequentialInt32VectorReader reader(po.GetArg(1));
    Int32VectorWriter writer(po.GetArg(2));
    int64 num_done = 0, in_frames = 0, out_frames = 0;
    for (; !reader.Done(); reader.Next(), ++num_done) {
      std::vector<int32> out;
      ResampleAlignment(reader.Value(), in_rate, out_rate, &out);
      in_frames += reader.Value().size();
      out_frames += out.size();
      writer.Write(reader.Key(), out);
    }
    bool ok = reader.Close();
    ok = writer.Close() && ok;
    LK_LOG << "Resampled " << num_done << " alignments from " << in_frames
           << " frames at " << in_rate << " fps to " << out_frames
           << " frames at " << out_rate << " fps.";
    return (ok && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
