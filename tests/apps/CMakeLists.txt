# The CLI contract, end to end. Every test runs through cli_check (cli_check.cc documents
# its checks): the exit status (0, or 2 for bad input), the output, and the files under the
# test's own --out directory, which cli_check clears first, read with the project's readers.
add_executable(cli_check cli_check.cc)
target_link_libraries(cli_check PRIVATE cs_io nlohmann_json::nlohmann_json)
if(TARGET cs_rl_ppo)
  target_link_libraries(cli_check PRIVATE cs_rl_ppo)
  target_compile_definitions(cli_check PRIVATE CS_CLI_CHECK_TORCH)
endif()
cs_warnings(cli_check)
# g++ 12 with -fsanitize=address warns "may be used uninitialized" inside libstdc++'s
# <regex> (std::function in _State): a false positive in the library header, fatal under
# -Werror in the CI's sanitizer build.
target_compile_options(cli_check PRIVATE -Wno-maybe-uninitialized)

# cs_cli_test(NAME <cli_check checks> -- <counterswarm arguments>)
function(cs_cli_test name)
  set(args ${ARGN})
  list(FIND args "--" sep)
  if(sep LESS 0)
    message(FATAL_ERROR "cs_cli_test(${name}): no -- before the counterswarm arguments")
  endif()
  math(EXPR at "${sep} + 1")
  list(INSERT args ${at} $<TARGET_FILE:counterswarm>)
  add_test(NAME ${name} COMMAND cli_check ${args})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endfunction()

set(runs ${CMAKE_BINARY_DIR}/test-runs)
# Bad input: exit status 2 and "counterswarm: error: <what>" on stderr, nothing written.
set(bad --expect-exit 2)

# --help and --version exit 0; a bad command line is a user error (exit 2).
cs_cli_test(cli_help --expect-output "^Usage: .*counterswarm" --expect-output "^  fly "
            --expect-output "^  perimeter " --expect-output "^  formation " -- --help)
cs_cli_test(cli_help_verb --expect-output "^Usage: .*fly" --expect-output "--drones"
            -- fly --help)
if(TARGET cs_rl_ppo)  # without libtorch `perimeter train` is a stub that says why
  cs_cli_test(cli_help_perimeter_train --expect-output "^Usage: .*train"
              --expect-output "--embedding" -- perimeter train --help)
endif()
cs_cli_test(cli_version --expect-output "^counterswarm [0-9]+\\.[0-9]+\\.[0-9]+$" -- --version)
cs_cli_test(cli_unknown_flag ${bad} --expect-stderr "^counterswarm: error: .*--no-such-flag"
            --out-dir ${runs}/unknown-flag --expect-no-file "*"
            -- fly --no-such-flag --out ${runs}/unknown-flag)
cs_cli_test(cli_no_verb ${bad} --expect-stderr "^counterswarm: error: .*subcommand" --)

# `counterswarm fly` (docs/fly.md): the default mission with two drones completes without
# crashes; the committed example files load; bad settings are clear errors (exit 2).
if(TARGET cs_world)
  set(fly_files --expect-file config.toml:file --expect-file meta.json:meta
                --expect-file replays/flight.json:replay=fly)
  cs_cli_test(cli_fly_default --expect-output "^mission completed: all drones$"
              --forbid-output "error" --out-dir ${runs}/fly-default ${fly_files}
              -- fly --drones 2 --out ${runs}/fly-default)
  cs_cli_test(cli_fly_example_files --expect-output "^mission completed: all drones$"
              --expect-output "^camera: [0-9]+ PNG files"
              --out-dir ${runs}/fly-files ${fly_files} --expect-file camera/*.png:png
              -- fly --settings ${CMAKE_SOURCE_DIR}/configs/fly-default.toml
                 --mission ${CMAKE_SOURCE_DIR}/configs/missions/square.toml --camera
                 --set fly.camera_every_s=10 --out ${runs}/fly-files)
  cs_cli_test(cli_fly_survey --expect-output "^mission completed: all drones$"
              --out-dir ${runs}/fly-survey ${fly_files}
              -- fly --mission ${CMAKE_SOURCE_DIR}/configs/missions/survey.toml
                 --drones 3 --threads 2 --out ${runs}/fly-survey)
  cs_cli_test(cli_fly_bad_key ${bad} --expect-stderr "^counterswarm: error: .*map\\.num_blokcs"
              --out-dir ${runs}/fly-bad --expect-no-file "*"
              -- fly --set map.num_blokcs=3 --out ${runs}/fly-bad)
  cs_cli_test(cli_fly_bad_threads ${bad} --expect-stderr "^counterswarm: error: .*--threads"
              --out-dir ${runs}/fly-bad-threads --expect-no-file "*"
              -- fly --threads 0 --out ${runs}/fly-bad-threads)
endif()

# Perimeter and formation verbs end to end (tiny budgets; each a few seconds).
if(TARGET cs_baselines)
  cs_cli_test(cli_perimeter_baselines --expect-output "^random +[0-9]"
              --expect-output "^greedy +[0-9]" --expect-output "^hungarian +[0-9]"
              --out-dir ${runs}/perimeter-baselines
              --expect-file perimeter-random.json:replay=perimeter
              --expect-file perimeter-greedy.json:replay=perimeter
              --expect-file perimeter-hungarian.json:replay=perimeter
              -- perimeter baselines --episodes 20 --seed 3 --replay ${runs}/perimeter-baselines)
  cs_cli_test(cli_perimeter_baselines_bad ${bad} --expect-stderr "^counterswarm: error: .*attackers"
              --out-dir ${runs}/perimeter-baselines-bad --expect-no-file "*"
              -- perimeter baselines --attackers 0 --replay ${runs}/perimeter-baselines-bad)
endif()
if(TARGET cs_env_formation)
  cs_cli_test(cli_formation_run
              --expect-output "^disk:10 N=25 seed=2: converged after [0-9]+ rounds"
              --out-dir ${runs}/formation-run --expect-file config.toml:file
              --expect-file meta.json:meta --expect-file replays/formation.json:replay=formation
              -- formation run --model disk:10 --agents 25 --seed 2 --out ${runs}/formation-run)
  cs_cli_test(cli_formation_bad_model ${bad} --expect-stderr "^counterswarm: error: .*nosuchradio"
              --out-dir ${runs}/formation-bad --expect-no-file "*"
              -- formation run --model nosuchradio --out ${runs}/formation-bad)
  cs_cli_test(cli_formation_bench --expect-output "^wrote .*formation.csv"
              --out-dir ${runs}/formation-bench --expect-file meta.json:meta
              --expect-file "formation.csv:csv=model,agents,trials,converged,not_converged,rounds_mean"
              --expect-file residual_vs_agents.svg:svg --expect-file rounds_vs_agents.svg:svg
              -- formation bench --models full,disk:3 --agents 10,20 --trials 2 --threads 2
                 --out ${runs}/formation-bench)
  cs_cli_test(cli_formation_bench_bad ${bad}
              --expect-stderr "^counterswarm: error: --agents: 'x' is not a whole number"
              --out-dir ${runs}/formation-bench-bad --expect-no-file "*"
              -- formation bench --agents 10,x --out ${runs}/formation-bench-bad)
endif()
# (CLI11 reports an unknown suite name as a missing subcommand.)
cs_cli_test(cli_bench_bad ${bad} --expect-stderr "^counterswarm: error: A subcommand is required"
            -- bench no_such_suite)

if(TARGET cs_rl_ppo)
  # train (2 v 2, one iteration) -> eval at other sizes and under radio models -> curves.
  # The run lives alone in perimeter/runs/ so that `perimeter curves` sees exactly it.
  set(run ${runs}/perimeter/runs/mean-s1)
  set(train_files --expect-file config.toml:file --expect-file meta.json:meta
                  --expect-file metrics.csv:metrics --expect-file checkpoints/latest.ckpt:checkpoint=mean)
  cs_cli_test(cli_perimeter_train --expect-output "^perimeter train: mean 2v2, [0-9]+ env steps"
              --out-dir ${run} ${train_files}
              -- perimeter train --embedding mean --defenders 2 --attackers 2
                 --steps 4096 --seed 1 --quiet --out ${run})
  set_tests_properties(cli_perimeter_train PROPERTIES FIXTURES_SETUP perimeter_run)
  cs_cli_test(cli_perimeter_train_exists ${bad} --expect-stderr "already holds a run"
              --files-in ${run} ${train_files}
              -- perimeter train --embedding mean --defenders 2 --attackers 2
                 --steps 4096 --out ${run})
  cs_cli_test(cli_perimeter_train_bad ${bad} --expect-stderr "^counterswarm: error: .*--embedding"
              --out-dir ${runs}/perimeter-train-bad --expect-no-file "*"
              -- perimeter train --embedding lstm --out ${runs}/perimeter-train-bad)
  cs_cli_test(cli_perimeter_train_bad_config ${bad}
              --expect-stderr "^counterswarm: error: .*clip"
              --out-dir ${runs}/perimeter-train-bad-config --expect-no-file "*"
              -- perimeter train --set ppo.clip=0 --out ${runs}/perimeter-train-bad-config)
  # eval works on a copy of the run (it writes eval.csv, eval.json and replays into it).
  set(eval_dir ${runs}/perimeter-eval)
  cs_cli_test(cli_perimeter_eval
              --expect-output "^mean +deterministic +trained size +straight +2v2 +4 +[01]\\.[0-9]+ \\[[01]\\.[0-9]+,[01]\\.[0-9]+\\] "
              --expect-output "^mean +deterministic +swarm size +straight +3v3 +4 "
              --expect-output "^greedy +baseline +trained size +straight +2v2 +4 "
              --expect-output "^mean +deterministic +radio full +straight +2v2 +4 "
              --expect-output "^mean +deterministic +radio disk:3 +straight +2v2 +4 "
              --forbid-output "refused" --forbid-output "^mean +sampled"
              --out-dir ${eval_dir} --copy-from ${run}
              --expect-file "eval.csv:csv=policy,mode,scenario,strategy,defenders,attackers,episodes,win_rate,win_low,win_high"
              --expect-file eval.json:json
              --expect-file replays/eval_mean_*_2v2_ep0.json:replay=perimeter
              -- perimeter eval ${eval_dir} --episodes 4 --sizes 3 --radios full,disk:3
                 --replays 1 --no-sampled)
  cs_cli_test(cli_perimeter_eval_bad_radio ${bad} --expect-stderr "^counterswarm: error: .*warp_drive"
              --out-dir ${runs}/perimeter-eval-bad --copy-from ${run}
              --expect-no-file "eval.*" --expect-no-file "replays/eval_*"
              -- perimeter eval ${runs}/perimeter-eval-bad --radios warp_drive)
  cs_cli_test(cli_perimeter_curves --expect-output "^run,mean-s1,mean,1,1,2,2,"
              --expect-output "^mean,,mean,,1,2,2,"
              --out-dir ${runs}/perimeter-curves
              --expect-file "summary.csv:csv=kind,run,embedding,seed,seeds,defenders,attackers,env_steps"
              --expect-file curves.svg:svg --expect-file curves_mean.svg:svg
              --expect-file mean-s1.metrics.csv:metrics
              -- perimeter curves ${runs}/perimeter/runs ${runs}/perimeter-curves)
  cs_cli_test(cli_perimeter_curves_bad ${bad}
              --expect-stderr "^counterswarm: error: .*no-such-runs is not a directory"
              --out-dir ${runs}/perimeter-curves-bad --expect-no-file "*"
              -- perimeter curves ${runs}/no-such-runs ${runs}/perimeter-curves-bad)
  cs_cli_test(cli_perimeter_curves_one_run --expect-output "^run,mean-s1,mean,1,1,2,2,"
              --out-dir ${runs}/perimeter-curves-one --expect-file summary.csv:csv=kind,run
              -- perimeter curves ${run} ${runs}/perimeter-curves-one)
  cs_cli_test(cli_perimeter_eval_bad_sizes ${bad} --expect-stderr "^counterswarm: error: --sizes"
              --out-dir ${runs}/perimeter-eval-bad-sizes --copy-from ${run}
              --expect-no-file "eval.*"
              -- perimeter eval ${runs}/perimeter-eval-bad-sizes --sizes 0)
  cs_cli_test(cli_perimeter_train_bad_seed ${bad} --expect-stderr "^counterswarm: error: .*--seed"
              --out-dir ${runs}/perimeter-train-bad-seed --expect-no-file "*"
              -- perimeter train --seed -1 --out ${runs}/perimeter-train-bad-seed)
  cs_cli_test(cli_perimeter_train_bad_steps ${bad} --expect-stderr "^counterswarm: error: .*--steps"
              --out-dir ${runs}/perimeter-train-bad-steps --expect-no-file "*"
              -- perimeter train --steps 99999999999999999999 --out ${runs}/perimeter-train-bad-steps)
  set_tests_properties(cli_perimeter_train_exists cli_perimeter_eval cli_perimeter_eval_bad_radio
                       cli_perimeter_curves cli_perimeter_curves_one_run cli_perimeter_eval_bad_sizes
                       PROPERTIES FIXTURES_REQUIRED perimeter_run)

  # Any env by name: train the flight env for one rollout, evaluate it, refuse bad input.
  set(flight ${runs}/flight/run)
  cs_cli_test(cli_train_flight --expect-output "^train flight: [0-9]+ env steps"
              --expect-output "^next: counterswarm eval"
              --out-dir ${flight} --expect-file config.toml:file --expect-file meta.json:meta
              --expect-file metrics.csv:metrics --expect-file checkpoints/latest.ckpt:file
              -- train --env flight --set ppo.num_envs=4 --set ppo.rollout_steps=16
                 --set ppo.minibatch_size=32 --steps 64 --quiet --out ${flight})
  set_tests_properties(cli_train_flight PROPERTIES FIXTURES_SETUP flight_run)
  cs_cli_test(cli_eval_flight
              --expect-output "^eval flight: 6 episodes"
              --expect-output "^  win rate [01]\\.[0-9]+ \\[95% CI [01]\\.[0-9]+, [01]\\.[0-9]+\\]"
              --expect-output "^  mean final_distance_m "
              --out-dir ${runs}/flight-eval --copy-from ${flight}
              --expect-file eval.json:json
              --expect-file "eval_episodes.csv:csv=episode,team_reward,length,win,loss,final_distance_m"
              -- eval ${runs}/flight-eval --episodes 6)
  set_tests_properties(cli_eval_flight PROPERTIES FIXTURES_REQUIRED flight_run)
  cs_cli_test(cli_train_bad_env ${bad} --expect-stderr "^counterswarm: error: .*unknown env 'warp'"
              --out-dir ${runs}/train-bad-env --expect-no-file "*"
              -- train --env warp --out ${runs}/train-bad-env)
  cs_cli_test(cli_train_no_env ${bad} --expect-stderr "^counterswarm: error: .*needs \\[env\\] name"
              --out-dir ${runs}/train-no-env --expect-no-file "*"
              -- train --out ${runs}/train-no-env)
endif()

# `counterswarm env`: the registry and env cards.
cs_cli_test(cli_env_list --expect-output "^flight " --expect-output "^perimeter " -- env list)
cs_cli_test(cli_env_describe_perimeter --expect-output "^env perimeter$"
            --expect-output "^agents per env: 20 "
            --expect-output "^  mates +set +19 x 2 "
            --expect-output "^  foe_mask +mask +20 "
            -- env describe perimeter --set num_defenders=20 --set num_attackers=20)
cs_cli_test(cli_env_describe_flight --expect-output "^env flight$"
            --expect-output "^  rotation +vector +9 +\\[-1, 1\\]"
            --expect-output "^action per agent: float32 x 4"
            -- env describe flight)
cs_cli_test(cli_env_describe_preset --expect-output "^agents per env: 10 "
            -- env describe perimeter --config ${CMAKE_SOURCE_DIR}/configs/perimeter-fig3.2.toml)
cs_cli_test(cli_env_describe_bad ${bad} --expect-stderr "^counterswarm: error: .*unknown env 'warp'"
            -- env describe warp)
cs_cli_test(cli_env_describe_bad_key ${bad} --expect-stderr "^counterswarm: error: .*num_defendrs"
            -- env describe perimeter --set num_defendrs=3)
