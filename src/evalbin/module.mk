# evalbin: evaluation programs that need several libraries (bsc-eval-lips:
# a face model, BSC names and phone timings).
BIN_LIBS_evalbin := eval face avsynth bsc matrix util base
