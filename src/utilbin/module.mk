# utilbin: copy-feats, copy-matrix, copy-vector, copy-int-vector, feat-to-dim,
# feat-to-len, compare-feats and other table tools.
BIN_LIBS_utilbin := matrix util
