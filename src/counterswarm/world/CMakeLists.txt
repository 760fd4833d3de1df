# world/: maps, the multi-drone world (physics + cascade per drone), sensing, camera,
# settings and mission scripts (DESIGN.md §2: sits on physics and control).
cs_library(NAME world
  SOURCES maps.cc camera.cc png.cc mission.cc settings.cc world.cc mission_runner.cc
    fly_session.cc config_file.cc
    sensors/sensor_params.cc sensors/imu.cc sensors/gps.cc sensors/barometer.cc
    sensors/magnetometer.cc sensors/sensor_suite.cc
  DEPS cs_common cs_io cs_math cs_physics cs_control Eigen3::Eigen)
