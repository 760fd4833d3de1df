# env/ holds the env core, one library per env (cs_env_<name>), and the registry above them;
# cs_env bundles whichever exist. `core` must come first, `registry` last.
add_library(cs_env INTERFACE)
foreach(sub core formation perimeter dogfight flight registry)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
    target_link_libraries(cs_env INTERFACE cs_env_${sub})
  endif()
endforeach()
