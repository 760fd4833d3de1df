cs_test(NAME rl_ppo SOURCES ppo_test.cc DEPS cs_rl_ppo cs_baselines)
cs_test(NAME rl_ppo_schedule SOURCES ppo_schedule_test.cc DEPS cs_rl_ppo)
cs_test(NAME rl_ppo_env SOURCES env_ppo_test.cc DEPS cs_rl_ppo)
