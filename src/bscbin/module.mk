# bscbin: bsc-postprocess, compute-bsc-error, compute-mann-whitney,
# bsc-export (which reads face models for glTF), bsc-import.
BIN_LIBS_bscbin := bsc
