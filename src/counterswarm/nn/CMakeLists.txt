# nn/: set embeddings and actor-critic networks (libtorch), and the bridge to their fused
# twins in fused/. Only nn/ and rl/ link libtorch.
cs_library(NAME nn SOURCES embedding.cc actor_critic.cc fused_bridge.cc
           DEPS cs_fused cs_common ${TORCH_LIBRARIES})
# Lets code outside nn/ (bench/, apps/) compile its libtorch parts only when nn/ exists.
target_compile_definitions(cs_nn PUBLIC COUNTERSWARM_HAVE_TORCH=1)
