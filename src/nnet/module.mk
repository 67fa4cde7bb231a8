# nnet: network components, the network container, model I/O, cross-entropy
# training (minibatch SGD with momentum, newbob schedule), model averaging.
LIB_DEPS_nnet := matrix util base
LIB_EXT_nnet := -lopenblas
