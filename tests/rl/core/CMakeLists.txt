cs_test(NAME rl_core_trainer SOURCES trainer_test.cc DEPS cs_rl_core)
