cs_test(NAME rl_sac SOURCES replay_buffer_test.cc sac_test.cc DEPS cs_rl_sac)
