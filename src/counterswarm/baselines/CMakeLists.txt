cs_library(NAME baselines
  SOURCES intercept.cc
  DEPS cs_common cs_env_perimeter)
