# seqbin: nnet-train-smbr (sequence training), also installed as
# nnet-train-sbmr, the name the design card uses.
BIN_LIBS_seqbin := seq nnet hmm tree matrix util base

# The alias is a link to the same program, which names itself after argv[0].
bin/nnet-train-sbmr: bin/nnet-train-smbr
	ln -sf nnet-train-smbr $@
all: bin/nnet-train-sbmr
