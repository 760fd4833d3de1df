cs_library(NAME io
  SOURCES atomic_file.cc checkpoint.cc metrics_csv.cc run_dir.cc replay.cc svg_plot.cc
  DEPS cs_common nlohmann_json::nlohmann_json)
# The commit a binary was built from, recorded in meta.json (configure-time; "unknown" outside git).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE CS_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(CS_GIT_COMMIT)
  set_source_files_properties(run_dir.cc PROPERTIES COMPILE_DEFINITIONS
                              COUNTERSWARM_GIT_COMMIT="${CS_GIT_COMMIT}")
endif()
