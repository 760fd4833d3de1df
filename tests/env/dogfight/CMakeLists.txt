cs_test(NAME env_dogfight_config SOURCES dogfight_config_test.cc DEPS cs_env_dogfight)
cs_test(NAME env_dogfight_env SOURCES dogfight_env_test.cc DEPS cs_env_dogfight)
