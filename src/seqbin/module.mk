# seqbin: nnet-train-smbr (sequence training), also installed as
# nnet-train-sbmr, the name the design card uses.
BIN_LIBS_seqbin := seq nnet hmm tree matrix util base

# The alias is a link to the same program, which names itself after argv[0].
$(BIN_DIR)/nnet-train-sbmr: $(BIN_DIR)/nnet-train-smbr
	ln -sf nnet-train-smbr $@
all: $(BIN_DIR)/nnet-train-sbmr
