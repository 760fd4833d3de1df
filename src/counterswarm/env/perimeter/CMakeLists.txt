# Sources are added as they land (headers of the contract first).
cs_library(NAME env_perimeter
  SOURCES perimeter_config.cc
  DEPS cs_common cs_io)
