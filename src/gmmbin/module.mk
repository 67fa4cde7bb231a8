# gmmbin: GMM-HMM training and alignment programs (gmm-init-mono,
# align-equal, gmm-align, gmm-acc-stats-ali, gmm-sum-accs, gmm-est,
# gmm-info).
BIN_LIBS_gmmbin := gmm hmm tree matrix util base
