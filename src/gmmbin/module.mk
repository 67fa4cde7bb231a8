# gmmbin: GMM-HMM training and alignment programs (gmm-init-mono,
# align-equal, gmm-align, compile-train-graphs, gmm-align-compiled,
# gmm-acc-stats-ali, gmm-sum-accs, gmm-est, gmm-mixup, gmm-info).
BIN_LIBS_gmmbin := gmm hmm tree matrix util base
