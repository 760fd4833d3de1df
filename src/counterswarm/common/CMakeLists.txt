cs_library(NAME common
  SOURCES config.cc thread_pool.cc progress.cc
  DEPS fmt::fmt PkgConfig::TOMLPP Threads::Threads)
# toml++ compiled once (config.cc) instead of in every including file.
target_compile_definitions(cs_common PUBLIC TOML_HEADER_ONLY=0 TOML_EXCEPTIONS=1)
