# Decentralized line formation under radio models (issue 4); the BotNet case study.
cs_library(NAME env_formation
  SOURCES line_fit.cc formation.cc formation_grid.cc
  DEPS cs_common cs_comms cs_io Eigen3::Eigen)
