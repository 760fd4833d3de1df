cs_test(NAME common_config SOURCES config_test.cc DEPS cs_common)
cs_test(NAME common_rng SOURCES rng_test.cc DEPS cs_common)
cs_test(NAME common_thread_pool SOURCES thread_pool_test.cc DEPS cs_common)
cs_test(NAME common_data_dir SOURCES data_dir_test.cc DEPS cs_common)
