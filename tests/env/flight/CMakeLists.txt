cs_test(NAME env_flight SOURCES flight_env_test.cc DEPS cs_env_flight cs_test_allocation_counter)
