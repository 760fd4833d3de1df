# rl/core/: the trainer loop every algorithm plugs into (no libtorch).
cs_library(NAME rl_core SOURCES trainer.cc
           DEPS cs_env_core cs_io cs_common nlohmann_json::nlohmann_json)
