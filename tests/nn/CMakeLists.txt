cs_test(NAME nn_embedding SOURCES embedding_test.cc DEPS cs_nn)
cs_test(NAME nn_fused_bridge SOURCES fused_bridge_test.cc DEPS cs_nn)
# The torch reference of the SAC update lives with the benchmark that also runs it.
cs_test(NAME nn_fused_sac SOURCES fused_sac_test.cc DEPS cs_nn)
target_include_directories(test_nn_fused_sac PRIVATE ${CMAKE_SOURCE_DIR}/bench)
