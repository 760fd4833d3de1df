# Quadrotor physics: params, airframe loading, motor, aero, contact, dynamics.
file(GLOB CS_PHYSICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
cs_library(NAME physics SOURCES ${CS_PHYSICS_SOURCES} DEPS cs_common cs_math Eigen3::Eigen)
