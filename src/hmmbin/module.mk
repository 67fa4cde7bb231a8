# hmmbin: alignment tools (ali-to-pdf, ali-to-phones, show-alignments,
# convert-ali,
# ali-resample).
BIN_LIBS_hmmbin := hmm tree matrix util base
