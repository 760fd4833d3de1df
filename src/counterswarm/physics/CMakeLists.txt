# Quadrotor physics: params, airframe loading, motor, aero, contact, dynamics.
cs_library(NAME physics
  SOURCES quadrotor.cc airframe.cc motor.cc aero.cc contact.cc dynamics.cc
  DEPS cs_common cs_math Eigen3::Eigen)
