// ttsbin/espeak-synth.cc
#include <fstream>
#include <iostream>
#include <sstream>

#include "base/log.h"
#include "tts/espeak-synth.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  try {
    using namespace lipkit;
    const char *usage =
        "Speaks each line of a text list with espeak-ng, writing the audio as raw\n"
        "16-bit mono little-endian files <raw-dir>/<utt>.raw at 22050 Hz and, on stdout,\n"
        "one line per utterance: <utt> <num-samples> <sample-rate> then <phoneme> <start-sample>\n"
        "pairs (espeak-ng mnemonics; pauses start with '_').\n"
        "Input lines: <utt> <rate-wpm> <pitch 0..99> <text...>; rate or pitch '-' means the option.\n"
        "Usage: espeak-synth [options] <text-list-rxfilename> <raw-dir>\n"
        "e.g.: echo 'u1 - - hello world' | espeak-synth --voice=en+f2 - /tmp > timings.txt\n";
    ParseOptions po(usage);
    EspeakSynthOptions opts;
    opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    const std::string raw_dir = po.GetArg(2);
    Input in(po.GetArg(1));
    EspeakSynthesizer synth;
    int32 num_done = 0, num_fail = 0;
    double total_seconds = 0;
    std::string line;
    std::vector<int16> samples;
    std::vector<PhonemeEvent> events;
    for (int64 n = 1; std::getline(in.Stream(), line); ++n) {
      std::istringstream is(line);
      std::string utt, rate, pitch, text;
      if (!(is >> utt >> rate >> pitch) || !std::getline(is >> std::ws, text) || text.empty()) {
        LK_WARN << po.GetArg(1) << " line " << n << ": expected '<utt> <rate> <pitch> <text...>', got: " << line;
        ++num_fail;
        continue;
      }
      try {
        EspeakSynthOptions u = opts;
        if (rate != "-") u.rate = std::stoi(rate);
        if (pitch != "-") u.pitch = std::stoi(pitch);
        synth.Synthesize(text, u, &samples, &events);
        const std::string path = raw_dir + "/" + utt + ".raw";
        std::ofstream os(path, std::ios::binary);
        // The machines this runs on are little-endian, as the format says.
        os.write(reinterpret_cast<const char *>(samples.data()), samples.size() * sizeof(int16));
        if (!os) LK_ERR << "cannot write " << path;
      } catch (const std::exception &e) {
        LK_WARN << "utterance " << utt << ": " << e.what();
        ++num_fail;
        continue;
      }
      std::cout << utt << ' ' << samples.size() << ' ' << synth.SampleRate();
      for (const PhonemeEvent &e : events) std::cout << ' ' << e.phoneme << ' ' << e.start_sample;
      std::cout << '\n';
      total_seconds += static_cast<double>(samples.size()) / synth.SampleRate();
      ++num_done;
    }
    LK_LOG << "synthesized " << num_done << " utterances (" << total_seconds << " s of audio), "
           << num_fail << " failed; " << opts.ToString();
    return (num_fail == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
