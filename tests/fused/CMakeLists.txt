cs_test(NAME fused_kernels SOURCES kernels_test.cc DEPS cs_fused)
cs_test(NAME fused_actor_critic SOURCES actor_critic_test.cc DEPS cs_fused)
cs_test(NAME fused_sac SOURCES sac_test.cc DEPS cs_fused)
