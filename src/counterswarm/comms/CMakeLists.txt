# comms/: radio link models. Positions in, delivered directed links out; depends only on
# common (and Eigen). Never sees the world or the envs (DESIGN.md §2).
cs_library(NAME comms
  SOURCES pdr.cc radio_config.cc radio_model.cc
  DEPS cs_common Eigen3::Eigen)
