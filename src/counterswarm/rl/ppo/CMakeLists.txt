# rl/ppo/: parameter-sharing PPO on any registered env, and its perimeter adapter (libtorch).
cs_library(NAME rl_ppo SOURCES ppo_math.cc fused_learner.cc ppo.cc perimeter_ppo.cc env_ppo.cc policy.cc
           DEPS cs_rl_core cs_nn cs_env_registry cs_env_perimeter cs_io cs_common ${TORCH_LIBRARIES} ${CMAKE_DL_LIBS})
