# onlinebin: online-animate (live lip sync from a microphone, a pipe or a
# file: frames written as soon as they are ready).
BIN_LIBS_onlinebin := online bsc feat nnet util base
