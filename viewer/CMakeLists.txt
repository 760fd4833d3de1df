# The report viewer (docs/report.md): TypeScript bundled by Vite into one self-contained
# file, <build>/viewer/counterswarm-viewer.js, which `counterswarm report` inlines into
# report.html. Its npm packages come from package-lock.json (`npm ci --ignore-scripts`:
# nothing runs or downloads after install); node_modules/ stays in this folder and is shared
# by every build tree. Without node and npm (scripts/install-deps) the viewer and its tests
# are skipped with a message, and `counterswarm report` says the bundle is missing.
find_program(CS_NODE node)
find_program(CS_NPM npm)
set(CS_VIEWER_DIR ${CMAKE_BINARY_DIR}/viewer)
set(CS_VIEWER_JS ${CS_VIEWER_DIR}/counterswarm-viewer.js PARENT_SCOPE)
set(CS_VIEWER_LIB ${CS_VIEWER_DIR}/lib/data.js PARENT_SCOPE)
if(NOT CS_NODE OR NOT CS_NPM)
  message(STATUS "viewer: node or npm not found; the report viewer and its tests are skipped "
                 "(scripts/install-deps installs them)")
  set(CS_HAVE_VIEWER OFF PARENT_SCOPE)
  return()
endif()
set(CS_HAVE_VIEWER ON PARENT_SCOPE)

set(here ${CMAKE_CURRENT_SOURCE_DIR})
# npm ci when package-lock.json changed (npm's hidden lock file in node_modules/ is the stamp;
# a fresh build tree runs it once, as Ninja has no record of that output yet).
set(installed ${here}/node_modules/.package-lock.json)
add_custom_command(OUTPUT ${installed}
  COMMAND ${CS_NPM} ci --no-audit --no-fund --ignore-scripts --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${installed}
  WORKING_DIRECTORY ${here}
  DEPENDS ${here}/package.json ${here}/package-lock.json
  COMMENT "viewer: npm ci (packages from package-lock.json)"
  VERBATIM)
file(GLOB_RECURSE CS_VIEWER_SOURCES CONFIGURE_DEPENDS ${here}/src/*.ts ${here}/src/*.css)
add_custom_command(OUTPUT ${CS_VIEWER_DIR}/counterswarm-viewer.js ${CS_VIEWER_DIR}/lib/data.js
  COMMAND ${CS_NODE} node_modules/typescript/bin/tsc --noEmit -p .
  COMMAND ${CMAKE_COMMAND} -E env CS_VIEWER_OUT=${CS_VIEWER_DIR}
          ${CS_NODE} node_modules/vite/bin/vite.js build
  COMMAND ${CS_NODE} node_modules/typescript/bin/tsc -p tsconfig.lib.json
          --outDir ${CS_VIEWER_DIR}/lib
  WORKING_DIRECTORY ${here}
  DEPENDS ${installed} ${CS_VIEWER_SOURCES} ${here}/vite.config.ts ${here}/tsconfig.json
          ${here}/tsconfig.lib.json
  COMMENT "viewer: type check and bundle (vite) into ${CS_VIEWER_DIR}"
  VERBATIM)
add_custom_target(viewer ALL DEPENDS ${CS_VIEWER_DIR}/counterswarm-viewer.js)
# An install carries the bundle next to its data (counterswarm report finds it there), and
# for `report --png` the export script with the one npm package it imports, playwright-core
# (no dependencies of its own; 14 MB), where node resolves it from the script:
# <data dir>/viewer/scripts/export-png.mjs and <data dir>/viewer/node_modules/playwright-core.
install(FILES ${CS_VIEWER_DIR}/counterswarm-viewer.js
        DESTINATION ${CMAKE_INSTALL_DATADIR}/counterswarm/viewer OPTIONAL)
install(FILES ${here}/scripts/export-png.mjs
        DESTINATION ${CMAKE_INSTALL_DATADIR}/counterswarm/viewer/scripts)
install(DIRECTORY ${here}/node_modules/playwright-core
        DESTINATION ${CMAKE_INSTALL_DATADIR}/counterswarm/viewer/node_modules OPTIONAL)
