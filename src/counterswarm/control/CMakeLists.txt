# SimpleFlight-style cascade: rate, attitude, velocity, position stages, mixer, cascade.
file(GLOB CS_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
cs_library(NAME control SOURCES ${CS_CONTROL_SOURCES} DEPS cs_physics cs_math)
