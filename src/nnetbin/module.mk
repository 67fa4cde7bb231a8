# nnetbin: nnet-init, nnet-info, nnet-forward, nnet-train-frame,
# nnet-compute-accuracy, nnet-copy, nnet-average.
BIN_LIBS_nnetbin := nnet matrix util base
