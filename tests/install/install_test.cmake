# Run by CTest (tests/install/CMakeLists.txt) with -DBUILD_DIR=... : installs the build into
# a temporary prefix outside the build tree (so the build-tree fallback to the source data
# cannot apply), moves the prefix, and runs the installed binary from another folder with
# COUNTERSWARM_DATA_DIR unset. Every step must exit 0; then, with the installed airframes
# removed, `fly` must fail (the data came from the prefix, not from the source tree).
cmake_minimum_required(VERSION 3.25)

string(RANDOM LENGTH 8 tag)
if(DEFINED ENV{TMPDIR})
  set(tmp $ENV{TMPDIR})
else()
  set(tmp /tmp)
endif()
set(work ${tmp}/counterswarm-install-test-${tag})
file(REMOVE_RECURSE ${work})
file(MAKE_DIRECTORY ${work}/elsewhere)

function(run expect_ok)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=COUNTERSWARM_DATA_DIR ${ARGN}
                  WORKING_DIRECTORY ${work}/elsewhere RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "$ ${ARGN}\n-> exit ${rc}\n${out}${err}")
  if(expect_ok AND NOT rc EQUAL 0)
    file(REMOVE_RECURSE ${work})
    message(FATAL_ERROR "expected exit status 0, got ${rc}: ${ARGN}")
  elseif(NOT expect_ok AND rc EQUAL 0)
    file(REMOVE_RECURSE ${work})
    message(FATAL_ERROR "expected a failure, got exit status 0: ${ARGN}")
  endif()
  set(last_output "${out}${err}" PARENT_SCOPE)
endfunction()

run(TRUE ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${work}/prefix)
file(RENAME ${work}/prefix ${work}/moved)  # relocatable: nothing points into the first prefix
set(prefix ${work}/moved)
set(bin ${prefix}/${CMAKE_INSTALL_BINDIR}/counterswarm)
set(data ${prefix}/${CMAKE_INSTALL_DATADIR}/counterswarm)
foreach(f ${bin} ${data}/airframes/generic_quad.toml ${data}/configs/fly-default.toml
          ${prefix}/${CMAKE_INSTALL_DOCDIR}/README.md ${prefix}/${CMAKE_INSTALL_DOCDIR}/docs/physics.md)
  if(NOT EXISTS ${f})
    file(REMOVE_RECURSE ${work})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()

run(TRUE ${bin} --version)
if(NOT last_output MATCHES "counterswarm [0-9]+\\.[0-9]+")
  file(REMOVE_RECURSE ${work})
  message(FATAL_ERROR "--version printed: ${last_output}")
endif()
run(TRUE ${bin} fly --drones 1 --out ${work}/elsewhere/fly-1)
run(TRUE ${bin} fly --drones 1 --settings ${data}/configs/fly-default.toml
    --out ${work}/elsewhere/fly-preset)

file(REMOVE_RECURSE ${data}/airframes)
run(FALSE ${bin} fly --drones 1 --out ${work}/elsewhere/fly-no-data)
if(NOT last_output MATCHES "airframe")
  file(REMOVE_RECURSE ${work})
  message(FATAL_ERROR "without airframes, expected an error naming the airframe: ${last_output}")
endif()

file(REMOVE_RECURSE ${work})
