cmake_minimum_required(VERSION 3.25)
project(counterswarm VERSION 0.1.0 LANGUAGES CXX)

# C++20 everywhere; libtorch 1.13's headers compile under C++20 with g++ 12.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(COUNTERSWARM_WITH_TORCH "Build nn/ and rl/ (needs libtorch-dev)" ON)
option(COUNTERSWARM_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
option(COUNTERSWARM_NATIVE "Tune for the build machine (-march=native)" OFF)
option(COUNTERSWARM_WERROR "Treat compiler warnings in our code as errors (CI turns it on)" OFF)

include(GNUInstallDirs)
include(cmake/CounterswarmHelpers.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
if(COUNTERSWARM_WITH_TORCH)
  find_package(Torch REQUIRED)
endif()

enable_testing()

# Source root on the include path: includes read "counterswarm/physics/...".
set(COUNTERSWARM_SRC_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/src)
add_compile_definitions(COUNTERSWARM_VERSION="${PROJECT_VERSION}")
# The data dir is not a global definition: common/data_dir.cc finds it (README "Install").

# Layers, bottom to top (docs/design.md §2). A module may link only modules listed before it.
# Adding a module = one name here (src/counterswarm/<name>/ and tests/<name>/ must exist);
# a listed folder that is missing, or a module folder not listed, is a configure error.
set(COUNTERSWARM_MODULES common fused math io physics control world comms env baselines eval)
# The modules that link libtorch; built only with COUNTERSWARM_WITH_TORCH.
set(COUNTERSWARM_TORCH_MODULES nn rl)
if(COUNTERSWARM_WITH_TORCH)
  cs_add_modules(BASE src/counterswarm ${COUNTERSWARM_MODULES} ${COUNTERSWARM_TORCH_MODULES})
else()
  cs_add_modules(BASE src/counterswarm ${COUNTERSWARM_MODULES} ALSO ${COUNTERSWARM_TORCH_MODULES})
endif()

add_subdirectory(bench)
add_subdirectory(apps/counterswarm)
# The report viewer bundle (viewer/, TypeScript + Vite; skipped with a message without node).
add_subdirectory(viewer)
add_subdirectory(tests)

# Python bindings (python/, docs/python.md) for Debian's /usr/bin/python3 when pybind11 is
# found (pybind11-dev); not in sanitizer builds (the interpreter is not instrumented).
if(NOT COUNTERSWARM_SANITIZE)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(pybind11_FOUND AND Python_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "pybind11 or Python development files not found: no Python bindings")
  endif()
endif()

# `cmake --install build/release --prefix P` (or `make install PREFIX=P`): the binary in
# P/bin, airframes and presets in P/share/counterswarm/{airframes,configs}, docs in
# P/share/doc/counterswarm/{README.md,docs/}. The installed binary finds its data relative
# to itself, so P can be moved (common/data_dir.h); tests/install checks it.
install(TARGETS counterswarm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/counterswarm)
install(DIRECTORY configs DESTINATION ${CMAKE_INSTALL_DATADIR}/counterswarm)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs DESTINATION ${CMAKE_INSTALL_DOCDIR})  # README.md links docs/*.md
