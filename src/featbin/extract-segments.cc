// featbin/extract-segments.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <cmath>
#include <iostream>

#include "base/log.h"
#include "feat/wave-table.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"
#include "util/text-utils.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Extract segments from a large audio file in WAV format.  Each line\n"
        "of the segments file is\n"
        "  <segment-id> <recording-id> <start-time> <end-time> [<channel>]\n"
        "with times in seconds (end -1: to the end of the recording).\n"
        "\n"
        "Usage: extract-segments [options] <wav-rspecifier> "
        "<segments-file> <wav-wspecifier>\n"
        "e.g.: extract-segments scp:wav/wav.scp feat/segments "
        "ark:/dev/null\n";
    ParseOptions po(usage);
    float min_segment_length = 0.1f, max_overshoot = 0.5f;
    po.Register("min-segment-length", &min_segment_length,
                "Minimum segment length in seconds (reject shorter segments)");
    po.Register("max-overshoot", &max_overshoot,
                "End segments overshooting audio by less than this (in "
                "seconds) are truncated, else rejected.");
    po.Read(argc, argv);
    if (po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    WaveScriptIndex recordings(po.GetArg(1));
    Input segments(po.GetArg(2));
    WaveArchiveWriter writer(po.GetArg(3));
    int64 num_done = 0, num_failed = 0, lineno = 0;
    std::string line;
    while (std::getline(segments.Stream(), line)) {
      lineno++;
      std::vector<std::string> f;
      SplitStringToVector(line, " \t\r", true, &f);
      if (f.empty()) continue;
      double start, end;
      int32 channel = -1;
      if ((f.size() != 4 && f.size() != 5) ||
          !ConvertStringToReal(f[2], &start) || !ConvertStringToReal(f[3], &end) ||
          (f.size() == 5 && !ConvertStringToInteger(f[4], &channel))) {
        LK_WARN << "Invalid line " << lineno << " in segments file: " << line;
        num_failed++;
        continue;
      }
      const std::string &segment = f[0], &recording = f[1];
      if (start < 0 || (end != -1.0 && end <= 0) || (end > 0 && start >= end)) {
        LK_WARN << "Invalid line " << lineno
                << " in segments file [bad start/end times]: " << line;
        num_failed++;
        continue;
      }
      if (!recordings.HasKey(recording)) {
        LK_WARN << "Could not find recording " << recording
                << ", skipping segment " << segment;
        num_failed++;
        continue;
      }
      try {
        float fs;
        const MatrixF &wave = recordings.Value(recording, &fs);
        const int64 num_samp = wave.cols();
        const int32 num_chan = static_cast<int32>(wave.rows());
        const int64 start_samp = static_cast<int64>(std::round(start * fs));
        int64 end_samp =
            end == -1.0 ? num_samp : static_cast<int64>(std::round(end * fs));
        if (start_samp >= num_samp)
          LK_ERR << "Start sample out of range " << start_samp << " [length: "
                 << num_samp << "], skipping segment " << segment;
        if (end_samp > num_samp) {
          if (end_samp >= num_samp + static_cast<int64>(max_overshoot * fs))
            LK_ERR << "End sample too far out of range " << end_samp
                   << " [length: " << num_samp << "], skipping segment "
                   << segment;
          end_samp = num_samp;
        }
        if (end_samp <=
            start_samp + static_cast<int64>(std::round(min_segment_length * fs)))
          LK_ERR << "Segment " << segment << " too short, skipping it.";
        if (channel >= num_chan)
          LK_ERR << "Segment " << segment << " asks for channel " << channel
                 << " but recording " << recording << " has " << num_chan;
        // A channel given on the line selects that channel; otherwise all.
        if (channel >= 0)
          writer.Write(segment, fs,
                       wave.block(channel, start_samp, 1, end_samp - start_samp));
        else
          writer.Write(segment, fs,
                       wave.block(0, start_samp, num_chan, end_samp - start_samp));
        num_done++;
      } catch (const Error &e) {
        LK_WARN << e.message();
        num_failed++;
      }
    }
    bool ok = writer.Close();
    LK_LOG << "Successfully processed " << num_done << " segments; "
           << num_failed << " failed.";
    return (ok && num_failed == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
