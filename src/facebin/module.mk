# facebin: bsc-make-generic-model, bsc-make-subject, bsc-copy-model,
# bsc-synth-rgbd, bsc-fit-rgbd, bsc-personalize, bsc-eval-fit, bsc-render.
BIN_LIBS_facebin := face matrix util
