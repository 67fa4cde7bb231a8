# face: blendshape models, meshes, OBJ rigs, cameras, rigid transforms, depth
# and colour rendering, RGB-D utterance I/O, ICP and the BSC solver.
LIB_DEPS_face := matrix util base
LIB_EXT_face := -lpng
