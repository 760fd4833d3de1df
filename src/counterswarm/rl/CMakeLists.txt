# rl/ holds one library per algorithm (cs_rl_<name> in rl/<name>/); cs_rl bundles them.
# Adding an algorithm = one name in this list (and in tests/rl/CMakeLists.txt).
set(CS_RL_MODULES core ppo sac league)
cs_add_modules(${CS_RL_MODULES})
add_library(cs_rl INTERFACE)
foreach(module ${CS_RL_MODULES})
  target_link_libraries(cs_rl INTERFACE cs_rl_${module})
endforeach()
