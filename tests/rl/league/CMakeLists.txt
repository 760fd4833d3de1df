cs_test(NAME rl_league SOURCES opponent_sampler_test.cc league_test.cc DEPS cs_rl_league)
