cs_library(NAME env_dogfight
  SOURCES dogfight_config.cc dogfight_env.cc
  DEPS cs_common cs_math cs_physics cs_control cs_world cs_env_core)
