# ttsbin: espeak-synth and flite-synth (speech with phone timings for egs/synth).
BIN_LIBS_ttsbin := tts feat util
