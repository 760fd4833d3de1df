# nn/: set embeddings and actor-critic networks (libtorch), and fused/, their libtorch-free
# fused CPU twins (docs/performance.md, "Fused networks"). Only nn/ and rl/ link libtorch.
cs_library(NAME nn_fused
           SOURCES fused/kernels.cc fused/params.cc fused/mlp.cc fused/set_embedding.cc
                   fused/actor_critic.cc fused/adam.cc
           DEPS cs_common)
# The kernels are written as a·b + c: let GCC contract them into FMA instructions in the
# AVX2/AVX-512 variants (ISO C++ mode turns contraction off by default).
set_source_files_properties(fused/kernels.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")
cs_library(NAME nn SOURCES embedding.cc actor_critic.cc fused/torch_bridge.cc
           DEPS cs_nn_fused cs_common ${TORCH_LIBRARIES})
# Lets code outside nn/ (bench/, apps/) compile its libtorch parts only when nn/ exists.
target_compile_definitions(cs_nn PUBLIC COUNTERSWARM_HAVE_TORCH=1)
