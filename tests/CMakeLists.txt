# Helpers every test binary links (ErrorOf, TempDir).
add_subdirectory(support)

# One folder per module, mirroring src/counterswarm/: the module lists are the root
# CMakeLists.txt's, then the CLI (apps), the installed binary (install) and the report
# viewer (viewer).
if(COUNTERSWARM_WITH_TORCH)
  cs_add_modules(${COUNTERSWARM_MODULES} ${COUNTERSWARM_TORCH_MODULES} apps install viewer ALSO support)
else()
  cs_add_modules(${COUNTERSWARM_MODULES} apps install viewer ALSO ${COUNTERSWARM_TORCH_MODULES} support)
endif()
