# nnet: network components, the network container, model I/O, the epoch
# driver (resume, checkpoints, curve, newbob) shared by the trainers, cross-entropy
# training (minibatch SGD with momentum, newbob schedule), model averaging.
LIB_DEPS_nnet := matrix util base
LIB_EXT_nnet := -lopenblas
