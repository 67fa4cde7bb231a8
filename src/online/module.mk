# online: live lip sync in the manner of Kaldi's online2: features computed
# as samples arrive (resampled on the fly), the network run on chunks as soon
# as its right context is there, and the streaming post-processing; the
# OnlineLipSync object that joins them from a regressor directory.
LIB_DEPS_online := bsc nnet feat matrix util base
LIB_EXT_online :=
