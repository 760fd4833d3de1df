# The report viewer (viewer/, docs/report.md): its data layer under node's test runner,
# `report --png` from an installed tree, and the report pages in headless chromium
# (playwright-core from viewer/node_modules). Skipped, with a message, without node (the
# viewer is not built then) or without chromium (scripts/install-deps installs both).
if(NOT CS_HAVE_VIEWER)
  message(STATUS "tests/viewer: no viewer build (node/npm missing); viewer tests skipped")
  return()
endif()
set(here ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME viewer_data COMMAND ${CS_NODE} --test ${here}/data.test.mjs)
set_tests_properties(viewer_data PROPERTIES ENVIRONMENT "CS_VIEWER_LIB=${CS_VIEWER_LIB}" TIMEOUT 60)

find_program(CS_CHROMIUM NAMES chromium chromium-browser)
if(NOT CS_CHROMIUM)
  message(STATUS "tests/viewer: chromium not found; the browser tests are skipped")
  return()
endif()
# `report --png` from an installed tree (cmake --install into a temporary prefix).
add_test(NAME report_png_install
         COMMAND bash ${here}/install_png_test.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR}
                 ${CMAKE_INSTALL_BINDIR} ${CMAKE_INSTALL_DATADIR} ${here}/png_check.mjs)
set_tests_properties(report_png_install PROPERTIES TIMEOUT 120
                     ENVIRONMENT "CS_CHROMIUM=${CS_CHROMIUM}")
if(TARGET cs_rl_ppo)
  set(torch 1)
else()
  set(torch 0)
endif()
add_test(NAME viewer_browser
         COMMAND ${CS_NODE} --test --test-concurrency=1 ${here}/report_browser.test.mjs)
set_tests_properties(viewer_browser PROPERTIES TIMEOUT 240 ENVIRONMENT
  "COUNTERSWARM=$<TARGET_FILE:counterswarm>;CS_CHROMIUM=${CS_CHROMIUM};CS_PLAYWRIGHT=${CMAKE_SOURCE_DIR}/viewer/node_modules/playwright-core/index.mjs;CS_TEST_DIR=${CMAKE_BINARY_DIR}/test-runs/viewer;CS_ARTIFACTS=${CMAKE_BINARY_DIR}/test-artifacts/viewer;CS_HAVE_TORCH=${torch};CS_LEAGUE_SAMPLE=${CMAKE_SOURCE_DIR}/bench/results/dogfight-league-ego/seed1-zen3")
