// ttsbin/espeak-synth.cc
#include <iostream>
#include <string>

#include "base/log.h"
#include "tts/espeak-synth.h"
#include "tts/synth-list.h"
#include "util/parse-options.h"

int main(int argc, char *argv[]) {
  try {
    using namespace lipkit;
    const char *usage =
        "Speaks each line of a text list with espeak-ng, writing 16-bit mono WAV files\n"
        "<wav-dir>/<utt>.wav at --sample-rate (resampled from espeak-ng's 22050 Hz), with a\n"
        "second directory also <wav-dir-2>/<utt>.wav at --sample-rate-2 (from the same\n"
        "synthesis), and, on stdout, one line per utterance: <utt> <num-samples> <sample-rate>\n"
        "then <phoneme> <start-sample> pairs, counted in the synthesizer's own 22050 Hz stream\n"
        "(espeak-ng mnemonics; pauses start with '_').\n"
        "Input lines: <utt> <rate-wpm> <pitch 0..99> <text...>; rate or pitch '-' means the option;\n"
        "with --voice-per-line: <utt> <voice> <rate-wpm> <pitch> <text...> (many voices, one process).\n"
        "Usage: espeak-synth [options] <text-list-rxfilename> <wav-dir> [<wav-dir-2>]\n"
        "e.g.: echo 'u1 - - hello world' | espeak-synth --voice=en+f2 - /tmp > timings.txt\n";
    ParseOptions po(usage);
    EspeakSynthOptions opts;
    opts.Register(&po);
    SynthListOptions list_opts;
    list_opts.Register(&po);
    bool fresh_voice = true;
    po.Register("fresh-voice", &fresh_voice,
                "with --voice-per-line, speak each run of lines of one voice in a fresh copy of the "
                "initialized synthesizer (a forked child): espeak-ng carries state from one utterance "
                "to the next, and this makes a voice sound as in a process of its own");
    po.Read(argc, argv);
    if (po.NumArgs() != 2 && po.NumArgs() != 3) {
      po.PrintUsage();
      return 1;
    }
    opts.Validate();
    const std::vector<WaveOutput> outputs = list_opts.Outputs(po.GetArg(2), po.GetOptArg(3));
    EspeakSynthesizer synth;
    SynthFunction speak = [&](const SynthLine &line, std::vector<int16> *samples,
                              std::vector<PhonemeEvent> *events) {
      EspeakSynthOptions u = opts;
      if (line.voice != "-") u.voice = line.voice;
      if (line.rate != "-") u.rate = SynthLineInt(line.rate, "rate");
      if (line.pitch != "-") u.pitch = SynthLineInt(line.pitch, "pitch");
      synth.Synthesize(line.text, u, samples, events);
      return synth.SampleRate();
    };
    SynthListStats st = SynthesizeList(po.GetArg(1), list_opts.voice_per_line, speak, outputs, &std::cout,
                                      list_opts.voice_per_line && fresh_voice);
    LK_LOG << SynthListOptions::Summary(st, opts.ToString(), outputs);
    return (st.num_fail == 0 && st.num_done > 0) ? 0 : 1;
  } catch (const std::exception &e) {
    std::cerr << e.what() << '\n';
    return 1;
  }
}
