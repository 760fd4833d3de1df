# rl/ppo/: parameter-sharing PPO for the perimeter arena (libtorch).
cs_library(NAME rl_ppo SOURCES ppo_math.cc perimeter_ppo.cc
           DEPS cs_nn cs_env_perimeter cs_io cs_common ${TORCH_LIBRARIES} ${CMAKE_DL_LIBS})
