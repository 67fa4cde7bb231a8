# bscbin: bsc-postprocess, compute-bsc-error, compute-mann-whitney,
# bsc-export (which reads face models for glTF), bsc-import, bsc-map-names,
# bsc-to-visemes (ARKit BSCs to Oculus viseme weights by NNLS over the
# visemes' poses), bsc-retarget (ARKit BSCs to any rig's controls by a
# linear map), bsc-to-mouth-shapes (ARKit BSCs to Rhubarb Lip Sync's mouth
# shape cues, in its tsv, json and xml formats).
BIN_LIBS_bscbin := bsc
