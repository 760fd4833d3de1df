cs_library(NAME env_flight
  SOURCES flight_config.cc flight_env.cc
  DEPS cs_common cs_math cs_physics cs_control cs_world cs_env_core)
