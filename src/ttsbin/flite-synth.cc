// ttsbin/flite-synth.cc
#include <iostream>
#include <string>

#include "base/log.h"
#include "tts/flite-synth.h"
#include "tts/synth-list.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  try {
    using namespace lipkit;
    const char *usage =
        "Speaks each line of a text list with flite (in process, one voice load for the\n"
        "whole list), writing 16-bit mono WAV files <wav-dir>/<utt>.wav at --sample-rate\n"
        "(resampled by libsoxr where it is not the voice's own 16000 Hz), with a second\n"
        "directory also <wav-dir-2>/<utt>.wav at --sample-rate-2, and, on stdout, one line\n"
        "per utterance as espeak-synth writes it: <utt> <num-samples> <sample-rate> then\n"
        "<phone> <start-sample> pairs in the voice's own stream (flite's phones, pauses 'pau';\n"
        "each phone ends where the next starts, the last at the end of the audio).\n"
        "Input lines: <utt> <duration-stretch> <f0-mean-hz> <text...>; '-' means the option;\n"
        "with --voice-per-line: <utt> <voice> <duration-stretch> <f0-mean-hz> <text...>.\n"
        "Usage: flite-synth [options] <text-list-rxfilename> <wav-dir> [<wav-dir-2>]\n"
        "e.g.: echo 'u1 - - hello world' | flite-synth --voice=slt - /tmp > timings.txt\n";
    ParseOptions po(usage);
    FliteSynthOptions opts;
    opts.Register(&po);
    SynthListOptions list_opts;
    list_opts.Register(&po);
    po.Read(argc, argv);
    if (po.NumArgs() != 2 && po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    const std::vector<WaveOutput> outputs = list_opts.Outputs(po.GetArg(2), po.GetOptArg(3));
    FliteSynthesizer synth;
    SynthFunction speak = [&](const SynthLine &line, std::vector<int16> *samples,
                              std::vector<PhonemeEvent> *events) {
      FliteSynthOptions u = opts;
      if (line.voice != "-") u.voice = line.voice;
      if (line.rate != "-") u.duration_stretch = SynthLineFloat(line.rate, "duration stretch");
      if (line.pitch != "-") u.f0_mean = SynthLineFloat(line.pitch, "mean pitch");
      return synth.Synthesize(line.text, u, samples, events);
    };
    SynthListStats st = SynthesizeList(po.GetArg(1), list_opts.voice_per_line, speak, outputs, &std::cout);
    LK_LOG << SynthListOptions::Summary(st, opts.ToString(), outputs);
    return (st.num_fail == 0 && st.num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
