# nn/: set embeddings and actor-critic networks (libtorch). Only nn/ and rl/ link libtorch.
cs_library(NAME nn SOURCES embedding.cc actor_critic.cc DEPS cs_common ${TORCH_LIBRARIES})
# Lets code outside nn/ (bench/, apps/) compile its libtorch parts only when nn/ exists.
target_compile_definitions(cs_nn PUBLIC COUNTERSWARM_HAVE_TORCH=1)
