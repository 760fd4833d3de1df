cs_library(NAME baselines
  SOURCES assignment.cc dogfight_pilot.cc intercept.cc perimeter_baselines.cc
  DEPS cs_common cs_math cs_env_perimeter cs_env_dogfight)
