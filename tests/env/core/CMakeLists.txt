cs_test(NAME env_core_spec SOURCES env_spec_test.cc DEPS cs_env_core)
cs_test(NAME env_core_batched_env SOURCES batched_env_test.cc DEPS cs_env_core)
cs_test(NAME env_core_conformance SOURCES conformance_test.cc DEPS cs_env_registry)
