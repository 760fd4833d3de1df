# Every .cc here is one verb (or main.cc); they self-register (command.h).
file(GLOB CS_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(counterswarm ${CS_APP_SOURCES})
target_link_libraries(counterswarm PRIVATE cs_common cs_io CLI11::CLI11)
# zlib: `counterswarm report` deflates the replays' frames (report.cc, docs/report.md).
find_package(ZLIB REQUIRED)
target_link_libraries(counterswarm PRIVATE ZLIB::ZLIB)
# Modules add themselves to the app as they appear (the app sits on top of every layer).
foreach(lib cs_physics cs_control cs_world cs_comms cs_env cs_baselines cs_eval cs_nn cs_rl cs_bench)
  if(TARGET ${lib})
    target_link_libraries(counterswarm PRIVATE ${lib})
  endif()
endforeach()
target_link_libraries(counterswarm PRIVATE benchmark::benchmark)
cs_warnings(counterswarm)
# The binary lands at the top of the build tree: build/release/counterswarm.
set_target_properties(counterswarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
