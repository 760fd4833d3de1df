# rl/ holds one library per algorithm (cs_rl_<name>); cs_rl bundles whichever exist.
add_library(cs_rl INTERFACE)
foreach(sub core ppo sac league)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
    target_link_libraries(cs_rl INTERFACE cs_rl_${sub})
  endif()
endforeach()
