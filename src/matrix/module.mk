# matrix: Eigen aliases, Kaldi matrix/vector encodings, compressed matrices, BLAS glue.
LIB_DEPS_matrix := util base
LIB_EXT_matrix := -lopenblas
