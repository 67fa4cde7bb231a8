# treebin: decision-tree programs (acc-tree-stats, sum-tree-stats,
# cluster-phones, compile-questions, build-tree, tree-info).
BIN_LIBS_treebin := gmm hmm tree matrix util base
