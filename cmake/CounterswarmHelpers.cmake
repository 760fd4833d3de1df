# Helpers that keep each module's CMakeLists.txt to a few lines.

# Warnings for our own code only (third-party headers are SYSTEM includes).
function(cs_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local
                         -Wno-unused-parameter)
  if(COUNTERSWARM_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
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
