# bsc: blendshape coefficient names, post-processing (the paper's 4.2),
# error metrics, the Mann-Whitney U test, Live Link Face CSV, CSV and JSON,
# and glTF binary (.glb) export of a face model with its curves (which needs
# face for the mesh and its normals); non-negative least squares and the
# viseme decomposition; linear retargeting maps to other rigs; mouth shapes
# of 2D animation (Rhubarb Lip Sync's A-H, X) and its tsv/json/xml files.
LIB_DEPS_bsc := face matrix util base
LIB_EXT_bsc :=
