# Every bench/*.cc is one suite (plus the registry). OBJECT library: static registrations
# must not be dropped by the linker. Linked into `counterswarm bench`.
file(GLOB CS_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(cs_bench OBJECT ${CS_BENCH_SOURCES})
target_include_directories(cs_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${COUNTERSWARM_SRC_ROOT})
target_link_libraries(cs_bench PUBLIC cs_common benchmark::benchmark)
foreach(lib cs_physics cs_control cs_world cs_comms cs_env cs_baselines cs_fused cs_nn cs_rl)
  if(TARGET ${lib})
    target_link_libraries(cs_bench PUBLIC ${lib})
  endif()
endforeach()
cs_warnings(cs_bench)
