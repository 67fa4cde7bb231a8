# avsynthbin: phones-to-bsc.
BIN_LIBS_avsynthbin := avsynth
