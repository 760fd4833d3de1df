# SimpleFlight-style cascade: rate, attitude, velocity, position stages, mixer, cascade.
cs_library(NAME control
  SOURCES rate_controller.cc attitude_controller.cc velocity_controller.cc
          position_controller.cc mixer.cc cascade.cc
  DEPS cs_physics cs_math)
