# env/ holds the env core, one library per env (cs_env_<name> in env/<name>/) and the
# registry above them; cs_env bundles them. Adding an env = one name in this list (between
# core and registry, which must stay first and last) and in tests/env/CMakeLists.txt.
set(CS_ENVS core formation perimeter flight dogfight registry)
cs_add_modules(${CS_ENVS})
add_library(cs_env INTERFACE)
foreach(env ${CS_ENVS})
  target_link_libraries(cs_env INTERFACE cs_env_${env})
endforeach()
