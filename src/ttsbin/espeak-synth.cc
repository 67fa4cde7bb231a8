// ttsbin/espeak-synth.cc
#include <fstream>
#include <iostream>
#include <sstream>

#include "base/log.h"
#include "feat/resample.h"
#include "feat/wave-reader.h"
#include "matrix/matrix-common.h"
#include "tts/espeak-synth.h"
#include "util/kaldi-io.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  try {
    using namespace lipkit;
    const char *usage =
        "Speaks each line of a text list with espeak-ng, writing 16-bit mono WAV files\n"
        "<wav-dir>/<utt>.wav at --sample-rate (resampled from espeak-ng's 22050 Hz) and, on\n"
        "stdout, one line per utterance: <utt> <num-samples> <sample-rate> then <phoneme>\n"
        "<start-sample> pairs, counted in the synthesizer's own 22050 Hz stream (espeak-ng\n"
        "mnemonics; pauses start with '_').\n"
        "Input lines: <utt> <rate-wpm> <pitch 0..99> <text...>; rate or pitch '-' means the option.\n"
        "Usage: espeak-synth [options] <text-list-rxfilename> <wav-dir>\n"
        "e.g.: echo 'u1 - - hello world' | espeak-synth --voice=en+f2 - /tmp > timings.txt\n";
    ParseOptions po(usage);
    EspeakSynthOptions opts;
    opts.Register(&po);
    int32 sample_rate = 16000;
    po.Register("sample-rate", &sample_rate, "sample rate of the WAV files in Hz");
    po.Read(argc, argv);
    if (po.NumArgs() != 2) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    if (sample_rate < 8000 || sample_rate > 192000)
      LK_ERR << "--sample-rate must be in 8000..192000 Hz, got " << sample_rate;
    const std::string wav_dir = po.GetArg(2);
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
        std::vector<float> x(samples.begin(), samples.end());
        if (sample_rate != synth.SampleRate())
          x = Resample(x.data(), x.size(), synth.SampleRate(), sample_rate);
        MatrixF wave(1, x.size());
        for (size_t i = 0; i < x.size(); ++i) wave(0, i) = x[i];
        const std::string path = wav_dir + "/" + utt + ".wav";
        std::ostringstream os;
        WriteWave16(os, sample_rate, wave);
        WriteFileAtomic(path, os.str());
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
           << num_fail << " failed; " << opts.ToString() << ", WAV at " << sample_rate << " Hz";
    return (num_fail == 0 && num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
