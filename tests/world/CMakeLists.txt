cs_test(NAME world_maps SOURCES maps_test.cc DEPS cs_world)
cs_test(NAME world_camera SOURCES camera_test.cc DEPS cs_world)
cs_test(NAME world_png SOURCES png_test.cc DEPS cs_world)
cs_test(NAME world_mission SOURCES mission_test.cc DEPS cs_world)
target_compile_definitions(test_world_mission PRIVATE CS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The 4 x 10 000-tick determinism run is a separate CTest entry labelled slow.
cs_test(NAME world_world SOURCES world_test.cc DEPS cs_world
        SLOW World.DeterministicFor1And2ThreadsOver10000Ticks)
cs_test(NAME world_settings SOURCES settings_test.cc DEPS cs_world)
cs_test(NAME world_mission_runner SOURCES mission_runner_test.cc DEPS cs_world)
cs_test(NAME world_fly_session SOURCES fly_session_test.cc DEPS cs_world)
target_compile_definitions(test_world_fly_session PRIVATE CS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
cs_test(NAME world_sensors SOURCES sensors_test.cc DEPS cs_world cs_test_allocation_counter)
