# world/: maps, the multi-drone world (physics + cascade per drone), sensing, camera,
# settings and mission scripts (DESIGN.md §2: sits on physics and control).
cs_library(NAME world
  SOURCES maps.cc camera.cc png.cc mission.cc
  DEPS cs_common Eigen3::Eigen)
