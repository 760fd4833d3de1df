cs_library(NAME common
  SOURCES config.cc data_dir.cc thread_pool.cc progress.cc uniform_grid.cc
  DEPS fmt::fmt PkgConfig::TOMLPP Threads::Threads)
# toml++ compiled once (config.cc) instead of in every including file.
target_compile_definitions(cs_common PUBLIC TOML_HEADER_ONLY=0 TOML_EXCEPTIONS=1)
# Where the data lives (data_dir.h): the install layout relative to the binary, and for the
# build tree the absolute source and build paths -- for this one file only, so no other
# object depends on where the checkout lies (and ccache can share them across checkouts).
file(RELATIVE_PATH CS_INSTALL_DATA_REL ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/counterswarm)
set_source_files_properties(data_dir.cc PROPERTIES COMPILE_DEFINITIONS
  "COUNTERSWARM_INSTALL_DATA_REL=\"${CS_INSTALL_DATA_REL}\";COUNTERSWARM_BUILD_DIR=\"${CMAKE_BINARY_DIR}\";COUNTERSWARM_SOURCE_DATA_DIR=\"${CMAKE_SOURCE_DIR}/data\"")
