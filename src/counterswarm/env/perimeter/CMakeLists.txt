cs_library(NAME env_perimeter
  SOURCES perimeter_config.cc perimeter_arena.cc perimeter_env.cc
          perimeter_replay.cc
  DEPS cs_common cs_io cs_comms cs_env_core)
