# rl/league/: the dogfight's competitive self-play league (SAC generations against a pool of
# frozen ones), its players (random, scripted, frozen actors) and the round-robin tournament.
cs_library(NAME rl_league SOURCES player.cc opponent_sampler.cc league.cc tournament.cc match_replay.cc
           DEPS cs_rl_sac cs_rl_core cs_env_dogfight cs_baselines cs_fused cs_io cs_common)
