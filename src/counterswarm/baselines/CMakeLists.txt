cs_library(NAME baselines
  SOURCES assignment.cc intercept.cc perimeter_baselines.cc
  DEPS cs_common cs_env_perimeter)
