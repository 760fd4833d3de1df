cs_library(NAME env_core
  SOURCES env_spec.cc batch_buffers.cc batched_env.cc
  DEPS cs_common fmt::fmt)
