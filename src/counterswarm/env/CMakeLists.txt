# env/ holds one library per arena (cs_env_<name>); cs_env bundles whichever exist.
add_library(cs_env INTERFACE)
foreach(sub core formation perimeter dogfight)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
    target_link_libraries(cs_env INTERFACE cs_env_${sub})
  endif()
endforeach()
