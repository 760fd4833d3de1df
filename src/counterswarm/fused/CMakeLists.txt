# fused/: the fused CPU networks training runs on (model.backend = "fused"): dense-layer and
# attention kernels for AVX-512 / AVX2 / baseline x86-64, MLPs, set embeddings, the
# actor-critic, the SAC update and Adam, on flat buffers. No libtorch: nn/fused_bridge.h
# converts.
cs_library(NAME fused
           SOURCES kernels.cc params.cc mlp.cc set_embedding.cc actor_critic.cc adam.cc sac.cc
           DEPS cs_common)
# The kernels are written as a·b + c: let GCC contract them into FMA instructions in the
# AVX2/AVX-512 variants (ISO C++ mode turns contraction off by default).
set_source_files_properties(kernels.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")
# Adam's loop vectorises only when sqrt need not set errno (its argument is never negative).
set_source_files_properties(adam.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
