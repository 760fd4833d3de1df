# The registry sits above every env library: it is the one place that lists them.
cs_library(NAME env_registry
  SOURCES env_registry.cc
  DEPS cs_common cs_env_core cs_env_perimeter cs_env_flight cs_env_dogfight)
