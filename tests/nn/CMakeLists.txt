cs_test(NAME nn_embedding SOURCES embedding_test.cc DEPS cs_nn)
cs_test(NAME nn_fused_bridge SOURCES fused_bridge_test.cc DEPS cs_nn)
