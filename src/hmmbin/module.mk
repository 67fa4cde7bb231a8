# hmmbin: alignment tools (ali-to-pdf, ali-to-phones, show-alignments,
# convert-ali, ali-resample) and compute-vad-from-posteriors (voice activity
# from the acoustic model's posterior mass on the silence phones' pdfs).
BIN_LIBS_hmmbin := hmm tree feat matrix util base
