# ttsbin: espeak-synth (speech with phoneme timings for egs/synth).
BIN_LIBS_ttsbin := tts util
