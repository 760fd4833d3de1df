# The learning run (120 k env steps) is a separate CTest entry labelled slow.
cs_test(NAME rl_ppo SOURCES ppo_test.cc DEPS cs_rl_ppo cs_baselines
        SLOW PerimeterPpo.TinyArenaLearnsToBeatRandom)
