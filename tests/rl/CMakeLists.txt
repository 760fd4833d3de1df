# One folder per algorithm, mirroring src/counterswarm/rl/ (same list as there).
cs_add_modules(core ppo sac league)
