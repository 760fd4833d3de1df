# Helpers every test binary links (ErrorOf, TempDir).
add_subdirectory(support)

# One folder per module, mirroring src/counterswarm/. A folder appears when its module does.
foreach(module common math io physics control world comms env baselines eval nn rl apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    if(module STREQUAL "nn" OR module STREQUAL "rl")
      if(NOT COUNTERSWARM_WITH_TORCH)
        continue()
      endif()
    endif()
    add_subdirectory(${module})
  endif()
endforeach()
