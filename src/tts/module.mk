# tts: speech synthesis with phone timings, in process, through espeak-ng's C
# API and flite's library and voices, for the synthetic corpus of egs/synth.
LIB_DEPS_tts := base util matrix feat
LIB_EXT_tts := -lespeak-ng -lflite_cmu_us_slt -lflite_cmu_us_awb -lflite_cmu_us_rms -lflite_cmu_us_kal16 -lflite_cmu_us_kal -lflite_usenglish -lflite_cmulex -lflite -lm
