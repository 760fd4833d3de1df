cs_test(NAME rl_ppo SOURCES ppo_test.cc DEPS cs_rl_ppo cs_baselines)
