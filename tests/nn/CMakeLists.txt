cs_test(NAME nn_embedding SOURCES embedding_test.cc DEPS cs_nn)
cs_test(NAME nn_fused SOURCES fused_test.cc DEPS cs_nn)
