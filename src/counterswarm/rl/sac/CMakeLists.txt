# rl/sac/: Soft Actor-Critic on any registered env with continuous actions, on the fused
# SAC update (no libtorch calls; it lives under rl/ with the other trainers).
cs_library(NAME rl_sac SOURCES replay_buffer.cc sac.cc
           DEPS cs_rl_core cs_fused cs_env_core cs_io cs_common)
