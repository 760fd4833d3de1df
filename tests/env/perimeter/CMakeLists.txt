cs_test(NAME env_perimeter_config SOURCES perimeter_config_test.cc DEPS cs_env_perimeter)
cs_test(NAME env_perimeter_arena SOURCES perimeter_arena_test.cc DEPS cs_env_perimeter)
cs_test(NAME env_perimeter_env SOURCES perimeter_env_test.cc DEPS cs_env_perimeter)
cs_test(NAME env_perimeter_replay SOURCES perimeter_replay_test.cc DEPS cs_env_perimeter)
