// featbin/wav-to-duration.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include <iostream>

#include "base/log.h"
#include "feat/wave-table.h"
#include "util/parse-options.h"
#include "util/table-types.h"

int main(int argc, char *argv[]) {
  using namespace lipkit;
  try {
    const char *usage =
        "Read audio files and output an archive of their durations in\n"
        "seconds (from the header; pipes are read to the end).\n"
        "\n"
        "Usage: wav-to-duration [options] <wav-rspecifier> "
        "<duration-wspecifier>\n"
        "e.g.: wav-to-duration scp:wav/wav.scp ark,t:-\n";
    ParseOptions po(usage);
    bool read_entire_file = false;
    po.Register("read-entire-file", &read_entire_file,
                "If true, read the audio to the end and count the samples "
                "instead of trusting the header");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    SequentialWaveReader reader(po.GetArg(1));
    BaseFloatWriter writer(po.GetArg(2));
    int64 num_done = 0, num_failed = 0;
    double sum = 0.0;
    std::vector<float> block;
    for (; !reader.Done(); reader.Next()) {
      try {
        WaveSource wave;
        reader.OpenValue(&wave);
        int64 n = wave.NumSamples();
        if (n < 0 || read_entire_file) {
          block.resize(65536 * wave.NumChannels());
          n = 0;
          int64 got;
          while ((got = wave.ReadFrames(block.data(), 65536)) > 0) n += got;
        }
        wave.Close();
        const double duration = n / static_cast<double>(wave.SampFreq());
        writer.Write(reader.Key(), static_cast<float>(duration));
        sum += duration;
        num_done++;
      } catch (const Error &e) {
        LK_WARN << e.message();
        num_failed++;
      }
    }
    bool ok = reader.Close() && writer.Close();
    LK_LOG << "Printed duration for " << num_done << " audio files; "
           << num_failed << " failed.  Mean duration was "
           << (num_done > 0 ? sum / num_done : 0.0) << " seconds.";
    return (ok && num_failed == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
