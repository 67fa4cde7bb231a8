# bscbin: bsc-postprocess, compute-bsc-error, compute-mann-whitney,
# bsc-export, bsc-import.
BIN_LIBS_bscbin := bsc
