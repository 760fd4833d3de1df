# eval/: evaluation matrices and learning-curve summaries as library code (no libtorch):
# policies come in as callables, so the CLI, the report and the bindings share them.
cs_library(NAME eval
  SOURCES wilson_interval.cc perimeter_eval.cc learning_curves.cc
  DEPS cs_baselines cs_env_perimeter cs_comms cs_io cs_common nlohmann_json::nlohmann_json)
