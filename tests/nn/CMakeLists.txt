cs_test(NAME nn_embedding SOURCES embedding_test.cc DEPS cs_nn)
