# The learning run (120 k env steps) is a separate CTest entry labelled slow.
cs_test(NAME rl_ppo SOURCES ppo_test.cc DEPS cs_rl_ppo cs_baselines
        SLOW PerimeterPpo.TinyArenaLearnsToBeatRandom)
cs_test(NAME rl_ppo_schedule SOURCES ppo_schedule_test.cc DEPS cs_rl_ppo)
cs_test(NAME rl_ppo_env SOURCES env_ppo_test.cc DEPS cs_rl_ppo)
cs_test(NAME rl_ppo_policy SOURCES policy_test.cc DEPS cs_rl_ppo)
cs_test(NAME rl_ppo_fused SOURCES fused_learner_test.cc DEPS cs_rl_ppo)
