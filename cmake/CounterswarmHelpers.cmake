# Helpers that keep each module's CMakeLists.txt to a few lines.

# cs_add_modules([BASE folder] common math io ... [ALSO names]): add_subdirectory() for each
# listed module folder (under BASE, default the current folder), in order. A listed folder
# without a CMakeLists.txt (missing or misspelt) is a configure error, and so is a folder
# with a CMakeLists.txt that the list does not name (it would silently not be built).
# ALSO <names> are folders that must exist but are not added here (e.g. nn rl when
# COUNTERSWARM_WITH_TORCH is OFF).
function(cs_add_modules)
  cmake_parse_arguments(ARG "" "BASE" "ALSO" ${ARGN})
  set(dir ${CMAKE_CURRENT_SOURCE_DIR})
  set(prefix "")
  if(ARG_BASE)
    set(dir ${dir}/${ARG_BASE})
    set(prefix ${ARG_BASE}/)
  endif()
  foreach(module ${ARG_UNPARSED_ARGUMENTS} ${ARG_ALSO})
    if(NOT EXISTS ${dir}/${module}/CMakeLists.txt)
      message(FATAL_ERROR "${CMAKE_CURRENT_LIST_FILE}: module '${module}' is listed but "
                          "${dir}/${module}/CMakeLists.txt does not exist")
    endif()
  endforeach()
  file(GLOB children RELATIVE ${dir} ${dir}/*/CMakeLists.txt)
  foreach(child ${children})
    get_filename_component(module ${child} DIRECTORY)
    if(NOT module IN_LIST ARG_UNPARSED_ARGUMENTS AND NOT module IN_LIST ARG_ALSO)
      message(FATAL_ERROR "${CMAKE_CURRENT_LIST_FILE}: folder '${module}' has a CMakeLists.txt "
                          "but is not in the module list; add it there")
    endif()
  endforeach()
  foreach(module ${ARG_UNPARSED_ARGUMENTS})
    add_subdirectory(${prefix}${module})
  endforeach()
endfunction()

# Warnings for our own code only (third-party headers are SYSTEM includes); -Werror with
# COUNTERSWARM_WERROR (CI turns it on).
function(cs_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local
                         -Wno-unused-parameter)
  if(COUNTERSWARM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(COUNTERSWARM_SANITIZE)
    # -fno-sanitize-recover: a UBSan finding aborts the program (and fails its test).
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined
                           -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(COUNTERSWARM_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()

# cs_library(NAME physics SOURCES a.cc b.cc DEPS cs_common Eigen3::Eigen)
# Defines target cs_<NAME> with the source root as public include directory.
function(cs_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_library(cs_${ARG_NAME} STATIC ${ARG_SOURCES})
  target_include_directories(cs_${ARG_NAME} PUBLIC ${COUNTERSWARM_SRC_ROOT})
  target_link_libraries(cs_${ARG_NAME} PUBLIC ${ARG_DEPS})
  cs_warnings(cs_${ARG_NAME})
endfunction()

# cs_test(NAME physics_dynamics SOURCES dynamics_test.cc DEPS cs_physics [LABELS slow]
#         [SLOW Suite.Test:Suite.Other])
# One GoogleTest executable per test file; registered with CTest under its name. Every test
# binary links cs_test_support (tests/support: ErrorOf, TempDir).
# SLOW names GoogleTest cases (a --gtest_filter pattern) that take long: they run as a second
# CTest entry <NAME>_slow labelled "slow" (`make asan` skips it with -LE slow), and <NAME>
# runs the rest. An entry whose filter selects no test fails, so a renamed slow test cannot
# silently stop running.
function(cs_test)
  cmake_parse_arguments(ARG "" "NAME;SLOW" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(test_${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(test_${ARG_NAME} PRIVATE ${ARG_DEPS} cs_test_support GTest::gtest
                        GTest::gtest_main)
  cs_warnings(test_${ARG_NAME})
  set(entries ${ARG_NAME})
  if(ARG_SLOW)
    add_test(NAME ${ARG_NAME} COMMAND test_${ARG_NAME} --gtest_filter=-${ARG_SLOW})
    add_test(NAME ${ARG_NAME}_slow COMMAND test_${ARG_NAME} --gtest_filter=${ARG_SLOW})
    list(APPEND entries ${ARG_NAME}_slow)
  else()
    add_test(NAME ${ARG_NAME} COMMAND test_${ARG_NAME})
  endif()
  set_tests_properties(${entries} PROPERTIES TIMEOUT 600
                       ENVIRONMENT "COUNTERSWARM_DATA_DIR=${CMAKE_SOURCE_DIR}/data"
                       FAIL_REGULAR_EXPRESSION "\\[==========\\] 0 tests from")
  if(ARG_LABELS)
    set_tests_properties(${entries} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
  if(ARG_SLOW)
    set(slow_labels slow ${ARG_LABELS})
    set_tests_properties(${ARG_NAME}_slow PROPERTIES LABELS "${slow_labels}")
  endif()
endfunction()
