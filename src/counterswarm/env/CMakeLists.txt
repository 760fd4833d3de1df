# env/ holds one library per env (cs_env_<name> in env/<name>/); cs_env bundles them.
# Adding an env = one name in this list (and in tests/env/CMakeLists.txt).
set(CS_ENVS formation perimeter)
cs_add_modules(${CS_ENVS})
add_library(cs_env INTERFACE)
foreach(env ${CS_ENVS})
  target_link_libraries(cs_env INTERFACE cs_env_${env})
endforeach()
