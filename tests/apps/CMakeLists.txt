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
# --help shows every option's default, and a --set example of the verb's own keys.
cs_cli_test(cli_help_defaults_fly --expect-output "--out TEXT=runs/fly "
            --expect-output "--drones INT.*=the settings' vehicles \\(1\\)"
            --expect-output "--set physics\\.substep_s=" -- fly --help)
cs_cli_test(cli_help_defaults_baselines --expect-output "--episodes INT=1000 "
            --expect-output "--baselines TEXT=random,greedy,hungarian "
            --expect-output "--set env\\.attackers\\.strategy=" --forbid-output "physics"
            -- perimeter baselines --help)
cs_cli_test(cli_help_defaults_formation --expect-output "--trials INT=100 "
            --expect-output "--models TEXT=full,disk:3," --forbid-output "physics"
            -- formation bench --help)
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
              --forbid-output "error" --forbid-output "warning" --out-dir ${runs}/fly-default
              ${fly_files} --expect-no-file checkpoints
              -- fly --drones 2 --out ${runs}/fly-default)
  set_tests_properties(cli_fly_default PROPERTIES FIXTURES_SETUP fly_run)
  cs_cli_test(cli_fly_example_files --expect-output "^mission completed: all drones$"
              --expect-output "^camera: [0-9]+ PNG files"
              --out-dir ${runs}/fly-files ${fly_files} --expect-file camera/*.png:png
              -- fly --settings ${CMAKE_SOURCE_DIR}/configs/fly-default.toml
                 --mission ${CMAKE_SOURCE_DIR}/configs/missions/square.toml --camera
                 --set fly.camera_every_s=10 --out ${runs}/fly-files)
  set_tests_properties(cli_fly_example_files PROPERTIES FIXTURES_SETUP fly_files_run)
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
  # Bad input is refused, never silently "fixed" (issue 10 section 4): exit status 2 and an
  # error naming what was wrong, before anything is printed or written.
  # Flags: --seed follows the seed rule of every verb (a whole number in [0, INT64_MAX],
  # as perimeter train and train check it); a missing file, a directory as a file, a bad
  # --drones / --threads exit 2 like every other user error.
  cs_cli_test(cli_fly_bad_seed_negative ${bad}
              --expect-stderr "^counterswarm: error: --seed: must be a whole number in \\[0, 9223372036854775807\\], got '-1'$"
              --forbid-output "[0-9]{25}" --out-dir ${runs}/fly-bad-seed --expect-no-file "*"
              -- fly --seed -1 --out ${runs}/fly-bad-seed)
  cs_cli_test(cli_fly_bad_seed_huge ${bad}
              --expect-stderr "^counterswarm: error: --seed: must be a whole number in \\[0, 9223372036854775807\\], got '99999999999999999999'$"
              --forbid-output "^counterswarm fly:" --out-dir ${runs}/fly-bad-seed-huge --expect-no-file "*"
              -- fly --seed 99999999999999999999 --out ${runs}/fly-bad-seed-huge)
  cs_cli_test(cli_fly_bad_drones ${bad}
              --expect-stderr "^counterswarm: error: --drones: must be a whole number in \\[1, 10000\\], got '-3'$"
              --out-dir ${runs}/fly-bad-drones --expect-no-file "*"
              -- fly --drones -3 --out ${runs}/fly-bad-drones)
  cs_cli_test(cli_fly_missing_settings ${bad}
              --expect-stderr "^counterswarm: error: --settings: .*no-such-settings\\.toml"
              --out-dir ${runs}/fly-missing-settings --expect-no-file "*"
              -- fly --settings ${CMAKE_CURRENT_SOURCE_DIR}/data/no-such-settings.toml
                 --out ${runs}/fly-missing-settings)
  cs_cli_test(cli_fly_settings_is_dir ${bad}
              --expect-stderr "^counterswarm: error: --settings: .*directory"
              --out-dir ${runs}/fly-settings-dir --expect-no-file "*"
              -- fly --settings ${CMAKE_CURRENT_SOURCE_DIR}/data --out ${runs}/fly-settings-dir)
  # A mission file without steps (or an empty one) is an error naming the file, not the
  # built-in square; so is a [mission] table without steps in a settings file.
  cs_cli_test(cli_fly_mission_no_steps ${bad}
              --expect-stderr "^counterswarm: error: .*mission-no-steps\\.toml: mission has no steps"
              --forbid-output "^counterswarm fly:" --out-dir ${runs}/fly-mission-no-steps
              --expect-no-file "*"
              -- fly --mission ${CMAKE_CURRENT_SOURCE_DIR}/data/mission-no-steps.toml
                 --out ${runs}/fly-mission-no-steps)
  cs_cli_test(cli_fly_mission_empty_file ${bad}
              --expect-stderr "^counterswarm: error: .*empty\\.toml: mission has no steps"
              --forbid-output "^counterswarm fly:" --out-dir ${runs}/fly-mission-empty
              --expect-no-file "*"
              -- fly --mission ${CMAKE_CURRENT_SOURCE_DIR}/data/empty.toml
                 --out ${runs}/fly-mission-empty)
  cs_cli_test(cli_fly_settings_mission_no_steps ${bad}
              --expect-stderr "^counterswarm: error: .*settings-mission-no-steps\\.toml:2: \\[mission\\] has no steps"
              --forbid-output "^counterswarm fly:" --out-dir ${runs}/fly-settings-mission-no-steps
              --expect-no-file "*"
              -- fly --settings ${CMAKE_CURRENT_SOURCE_DIR}/data/settings-mission-no-steps.toml
                 --out ${runs}/fly-settings-mission-no-steps)
  # Values out of range: wind, gains, start heading, goto targets outside the bounds,
  # vehicles whose bodies overlap at the start. Range errors in a file name FILE:LINE.
  cs_cli_test(cli_fly_bad_wind ${bad}
              --expect-stderr "^counterswarm: error: --set: physics\\.wind_mps entries must be within .*50 m/s, got \\[1000000, 0, 0\\]"
              --out-dir ${runs}/fly-bad-wind --expect-no-file "*"
              -- fly --set "physics.wind_mps=[1e6,0,0]" --out ${runs}/fly-bad-wind)
  cs_cli_test(cli_fly_bad_gain ${bad}
              --expect-stderr "^counterswarm: error: --set: control\\.rate\\.p entries must be in \\[0, 10\\], got \\[1000000000, 0\\.25, 0\\.25\\]"
              --out-dir ${runs}/fly-bad-gain --expect-no-file "*"
              -- fly --set "control.rate.p=[1e9,0.25,0.25]" --out ${runs}/fly-bad-gain)
  cs_cli_test(cli_fly_bad_settings_range ${bad}
              --expect-stderr "^counterswarm: error: .*bad-start-yaw\\.toml:4: vehicles\\[0\\]: .*start_yaw_deg must be in \\[-360, 360\\]"
              --out-dir ${runs}/fly-bad-start-yaw --expect-no-file "*"
              -- fly --settings ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-start-yaw.toml
                 --out ${runs}/fly-bad-start-yaw)
  cs_cli_test(cli_fly_goto_out_of_bounds ${bad}
              --expect-stderr "^counterswarm: error: .*steps\\[1\\].*goto target .*outside the world bounds"
              --forbid-output "^counterswarm fly:" --out-dir ${runs}/fly-goto-far --expect-no-file "*"
              -- fly --mission ${CMAKE_CURRENT_SOURCE_DIR}/data/mission-goto-far.toml
                 --out ${runs}/fly-goto-far)
  cs_cli_test(cli_fly_goto_huge ${bad}
              --expect-stderr "^counterswarm: error: .*mission-goto-huge\\.toml:6: mission step 1 \\(steps\\[1\\]\\): target_m"
              --forbid-output "^counterswarm fly:" --out-dir ${runs}/fly-goto-huge --expect-no-file "*"
              -- fly --mission ${CMAKE_CURRENT_SOURCE_DIR}/data/mission-goto-huge.toml
                 --out ${runs}/fly-goto-huge)
  cs_cli_test(cli_fly_overlapping_starts ${bad}
              --expect-stderr "^counterswarm: error: vehicles 'a' and 'b' start .* apart: their collision spheres overlap"
              --forbid-output "^counterswarm fly:" --out-dir ${runs}/fly-overlap --expect-no-file "*"
              -- fly --settings ${CMAKE_CURRENT_SOURCE_DIR}/data/overlapping-starts.toml
                 --out ${runs}/fly-overlap)
  cs_cli_test(cli_fly_row_overlaps ${bad}
              --expect-stderr "^counterswarm: error: vehicles 'drone0' and 'drone1' start 0\\.1 m apart"
              --forbid-output "^counterswarm fly:" --out-dir ${runs}/fly-row-overlap --expect-no-file "*"
              -- fly --drones 2 --set fly.spacing_m=0.1 --out ${runs}/fly-row-overlap)
  # A camera above 1 Mpx per snapshot (a 4096 x 4096 one takes about 11 s each) is warned
  # about before the flight; the default camera is not (cli_fly_example_files).
  cs_cli_test(cli_fly_big_camera_warns
              --expect-stderr "^counterswarm: warning: 1 camera\\(s\\) above 1000000 pixels per snapshot \\(vehicles\\[0\\] 'drone0': 1024 x 1000 px\\)"
              --out-dir ${runs}/fly-big-camera --expect-file camera/*.png:png
              -- fly --settings ${CMAKE_CURRENT_SOURCE_DIR}/data/big-camera.toml
                 --out ${runs}/fly-big-camera)
  # A reused --out (--force) keeps no file of the previous run (camera PNGs included), and
  # a fly run writes no empty checkpoints/ folder.
  cs_cli_test(cli_fly_out_force_clears_camera --expect-output "^mission completed: all drones$"
              --out-dir ${runs}/fly-force-camera --copy-from ${runs}/fly-files
              ${fly_files} --expect-no-file camera --expect-no-file checkpoints
              -- fly --force --out ${runs}/fly-force-camera)
  set_tests_properties(cli_fly_out_force_clears_camera PROPERTIES FIXTURES_REQUIRED fly_files_run)
  # --airframe picks every vehicle's airframe; an unknown one names where it was given and
  # lists the available ones, before anything is printed or written.
  cs_cli_test(cli_fly_airframe --expect-output "^counterswarm fly: 1 drone\\(s\\) \\(racer\\)"
              --expect-output "^mission completed: all drones$"
              --out-dir ${runs}/fly-airframe ${fly_files}
              -- fly --airframe racer --out ${runs}/fly-airframe)
  cs_cli_test(cli_fly_unknown_airframe ${bad}
              --expect-stderr "^counterswarm: error: --airframe: unknown airframe 'nosuch'.*available .*generic_quad"
              --forbid-output "^counterswarm fly:" --out-dir ${runs}/fly-bad-airframe --expect-no-file "*"
              -- fly --airframe nosuch --out ${runs}/fly-bad-airframe)
  cs_cli_test(cli_fly_unknown_airframe_file ${bad}
              --expect-stderr "^counterswarm: error: .*unknown-airframe\\.toml:3: vehicles\\[0\\]\\.airframe: unknown airframe 'no_such_frame'"
              --forbid-output "^counterswarm fly:" --out-dir ${runs}/fly-bad-airframe-file
              --expect-no-file "*"
              -- fly --settings ${CMAKE_CURRENT_SOURCE_DIR}/data/unknown-airframe.toml
                 --out ${runs}/fly-bad-airframe-file)
  # A --drones row that leaves the blocks map's clear area is refused (it would fly into boxes).
  cs_cli_test(cli_fly_row_too_long ${bad}
              --expect-stderr "^counterswarm: error: --drones 20: the row does not fit .*at most [0-9]+ drones fit"
              --forbid-output "^counterswarm fly:" --out-dir ${runs}/fly-row --expect-no-file "*"
              -- fly --drones 20 --out ${runs}/fly-row)
endif()

# One output-directory policy (README "The command line"): a verb that writes a run
# directory refuses a non-empty --out unless --force, which replaces a previous run
# directory (and only one: never a folder counterswarm did not write).
if(TARGET cs_world)
  cs_cli_test(cli_fly_out_exists ${bad}
              --expect-stderr "^counterswarm: error: --out .*fly-exists already exists and is not empty. pass --force"
              --out-dir ${runs}/fly-exists --copy-from ${runs}/fly-default
              --expect-file meta.json:meta --expect-file replays/flight.json:replay=fly
              -- fly --drones 2 --out ${runs}/fly-exists)
  cs_cli_test(cli_fly_out_force --expect-output "^mission completed: all drones$"
              --out-dir ${runs}/fly-force --copy-from ${runs}/formation-run
              ${fly_files} --expect-no-file replays/formation.json
              -- fly --force --out ${runs}/fly-force)
  cs_cli_test(cli_fly_out_force_not_run ${bad}
              --expect-stderr "^counterswarm: error: --force: .*not a counterswarm run directory"
              --out-dir ${runs}/fly-force-other --copy-from ${CMAKE_SOURCE_DIR}/configs/missions
              --expect-file square.toml:file --expect-no-file meta.json
              -- fly --force --out ${runs}/fly-force-other)
  set_tests_properties(cli_fly_out_exists PROPERTIES FIXTURES_REQUIRED fly_run)
  set_tests_properties(cli_fly_out_force PROPERTIES FIXTURES_REQUIRED formation_run)
endif()
if(TARGET cs_env_formation)
  cs_cli_test(cli_formation_run_exists ${bad}
              --expect-stderr "^counterswarm: error: --out .*formation-exists already exists and is not empty. pass --force"
              --out-dir ${runs}/formation-exists --copy-from ${runs}/formation-run
              --expect-file replays/formation.json:replay=formation
              -- formation run --agents 10 --out ${runs}/formation-exists)
  cs_cli_test(cli_formation_bench_exists ${bad}
              --expect-stderr "^counterswarm: error: --out .*formation-bench-exists already exists and is not empty. pass --force"
              --out-dir ${runs}/formation-bench-exists --copy-from ${runs}/formation-run
              --expect-file replays/formation.json:replay=formation --expect-no-file formation.csv
              -- formation bench --agents 10 --trials 1 --out ${runs}/formation-bench-exists)
  set_tests_properties(cli_formation_run_exists cli_formation_bench_exists
                       PROPERTIES FIXTURES_REQUIRED formation_run)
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
  # One list syntax: comma lists, and a repeated flag appends; space-separated is refused.
  cs_cli_test(cli_perimeter_baselines_list --expect-output "^random +[0-9]"
              --expect-output "^hungarian +[0-9]" --forbid-output "^greedy"
              -- perimeter baselines --episodes 2 --baselines random --baselines hungarian)
  cs_cli_test(cli_perimeter_baselines_comma --expect-output "^random +[0-9]"
              --expect-output "^greedy +[0-9]" --forbid-output "^hungarian"
              -- perimeter baselines --episodes 2 --baselines random,greedy)
  cs_cli_test(cli_perimeter_baselines_spaces ${bad}
              --expect-stderr "^counterswarm: error: .*not expected.*greedy"
              -- perimeter baselines --episodes 2 --baselines random greedy)
  # The env lives in [env] for every perimeter verb: a root-level env key says where it goes.
  cs_cli_test(cli_perimeter_baselines_root_key ${bad}
              --expect-stderr "^counterswarm: error: --set: 'num_defenders' is a key of the perimeter env: it belongs in the \\[env\\] table"
              -- perimeter baselines --episodes 2 --set num_defenders=3)
  cs_cli_test(cli_perimeter_baselines_old_layout ${bad}
              --expect-stderr "^counterswarm: error: .*perimeter-old-layout\\.toml:2: 'num_defenders' is a key of the perimeter env: it belongs in the .env. table"
              -- perimeter baselines --config ${CMAKE_CURRENT_SOURCE_DIR}/data/perimeter-old-layout.toml)
  cs_cli_test(cli_perimeter_baselines_bad_env_key ${bad}
              --expect-stderr "^counterswarm: error: .*perimeter-bad-env-key\\.toml:3: unknown key 'env\\.num_defendrs'"
              -- perimeter baselines --config ${CMAKE_CURRENT_SOURCE_DIR}/data/perimeter-bad-env-key.toml)
  cs_cli_test(cli_perimeter_baselines_env_key --expect-output "^perimeter baselines: 3 v 10, strategy swerve"
              -- perimeter baselines --episodes 2 --baselines greedy --set env.num_defenders=3
                 --set env.attackers.strategy=swerve)
  cs_cli_test(cli_perimeter_baselines_bad_seed ${bad}
              --expect-stderr "^counterswarm: error: --seed: must be a whole number in \\[0, 9223372036854775807\\], got '99999999999999999999'$"
              -- perimeter baselines --episodes 1 --seed 99999999999999999999)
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
  set_tests_properties(cli_formation_run PROPERTIES FIXTURES_SETUP formation_run)
  cs_cli_test(cli_formation_bad_seed ${bad}
              --expect-stderr "^counterswarm: error: --seed: must be a whole number in \\[0, 9223372036854775807\\], got '-1'$"
              --out-dir ${runs}/formation-bad-seed --expect-no-file "*"
              -- formation run --seed -1 --out ${runs}/formation-bad-seed)
  cs_cli_test(cli_formation_bad_model ${bad} --expect-stderr "^counterswarm: error: .*nosuchradio"
              --out-dir ${runs}/formation-bad --expect-no-file "*"
              -- formation run --model nosuchradio --out ${runs}/formation-bad)
  cs_cli_test(cli_formation_bench --expect-output "^wrote .*formation.csv"
              --expect-output "^model +agents +trials +converged +rounds_mean"
              --expect-output "^full +10 +2 +[0-2] " --expect-output "^disk:3 +20 +2 +[0-2] "
              --out-dir ${runs}/formation-bench --expect-file meta.json:meta
              --expect-file "formation.csv:csv=model,agents,trials,converged,not_converged,rounds_mean"
              --expect-file residual_vs_agents.svg:svg --expect-file rounds_vs_agents.svg:svg
              -- formation bench --models full --models disk:3 --agents 10,20 --trials 2
                 --threads 2 --out ${runs}/formation-bench)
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
  cs_cli_test(cli_perimeter_train_exists ${bad}
              --expect-stderr "already exists and is not empty. pass --resume to continue the run in it, --force to replace it"
              --files-in ${run} ${train_files}
              -- perimeter train --embedding mean --defenders 2 --attackers 2
                 --steps 4096 --out ${run})
  cs_cli_test(cli_perimeter_train_force --expect-output "^perimeter train: mean 2v2, [0-9]+ env steps"
              --out-dir ${runs}/perimeter-train-force --copy-from ${run} ${train_files}
              -- perimeter train --embedding mean --defenders 2 --attackers 2 --steps 4096
                 --force --quiet --out ${runs}/perimeter-train-force)
  cs_cli_test(cli_perimeter_train_resume_and_force ${bad} --expect-stderr "--resume .* or --force .*not both"
              --files-in ${run} ${train_files}
              -- perimeter train --resume --force --out ${run})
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
  set_tests_properties(cli_perimeter_train_exists cli_perimeter_train_resume_and_force
                       cli_perimeter_train_force cli_perimeter_eval cli_perimeter_eval_bad_radio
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
  # The dogfight league: two tiny generations, the tournament, a match with replays, bad input.
  set(dogfight ${runs}/dogfight/run)
  cs_cli_test(cli_dogfight_train --expect-output "^dogfight train: 2 generation\\(s\\) of 3000 env steps, pool g1, g2"
              --out-dir ${dogfight} --expect-file config.toml:file --expect-file meta.json:meta
              --expect-file league.json:json --expect-file generations/g1/metrics.csv:metrics
              --expect-file generations/g2/policy.ckpt:file
              --expect-file generations/g2/replays/vs_g1.json:replay=dogfight
              -- dogfight train --config ${CMAKE_SOURCE_DIR}/configs/dogfight-quick.toml
                 --set league.generations=2 --set league.steps_per_generation=3000
                 --set sac.learning_starts=500 --set env.episode_s=5.0 --quiet --out ${dogfight})
  set_tests_properties(cli_dogfight_train PROPERTIES FIXTURES_SETUP dogfight_run)
  cs_cli_test(cli_dogfight_eval --expect-output "^dogfight eval: 4 players, 4 episodes per ordered pair"
              --expect-output "^random +0 "
              --out-dir ${runs}/dogfight-eval --copy-from ${dogfight}
              --expect-file eval/tournament.json:json
              --expect-file "eval/pairs.csv:csv=trainee,trainer,episodes,wins,losses,draws"
              --expect-output "^g2 +g1 +2 "
              --expect-file "eval/succession.csv:csv=player,predecessor,generation,episodes,wins,losses,draws,interdictions,score"
              -- dogfight eval ${runs}/dogfight-eval --episodes 4)
  cs_cli_test(cli_dogfight_eval_sampled --expect-output "^dogfight eval: 4 players, 2 episodes per ordered pair, arena of generation 2, sampled actions"
              --out-dir ${runs}/dogfight-eval-sampled --copy-from ${dogfight}
              --expect-file "eval_sampled/succession.csv:csv=player,predecessor,generation"
              --expect-no-file "eval/*"
              -- dogfight eval ${runs}/dogfight-eval-sampled --episodes 2 --sampled)
  cs_cli_test(cli_dogfight_play --expect-output "^dogfight play: g2 \\(trainee\\) vs scripted"
              --out-dir ${runs}/dogfight-play --expect-file replays/episode_0001.json:replay=dogfight
              -- dogfight play g2 scripted --run ${dogfight} --episodes 2 --out ${runs}/dogfight-play)
  set_tests_properties(cli_dogfight_eval cli_dogfight_eval_sampled cli_dogfight_play
                       PROPERTIES FIXTURES_REQUIRED dogfight_run)
  cs_cli_test(cli_dogfight_bad_delta ${bad} --expect-stderr "^counterswarm: error: .*league.delta must be in \\[0, 1\\]"
              --out-dir ${runs}/dogfight-bad --expect-no-file "*"
              -- dogfight train --set league.delta=2 --out ${runs}/dogfight-bad)
  cs_cli_test(cli_dogfight_bad_health ${bad} --expect-stderr "^counterswarm: error: .*health"
              --out-dir ${runs}/dogfight-bad-health --expect-no-file "*"
              -- dogfight train --set env.generations=[{health=-1}] --out ${runs}/dogfight-bad-health)
  # An error only the arena finds (its airframe file) also leaves no run directory behind.
  cs_cli_test(cli_dogfight_unknown_airframe ${bad} --expect-stderr "^counterswarm: error: .*unknown airframe 'no_such_quad'"
              --out-dir ${runs}/dogfight-bad-airframe --expect-no-file "*"
              -- dogfight train --set env.airframe=no_such_quad --out ${runs}/dogfight-bad-airframe)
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
            -- env describe perimeter --set env.num_defenders=20 --set env.num_attackers=20)
cs_cli_test(cli_env_describe_flight --expect-output "^env flight$"
            --expect-output "^  rotation +vector +9 +\\[-1, 1\\]"
            --expect-output "^action per agent: float32 x 4"
            -- env describe flight)
cs_cli_test(cli_env_describe_preset --expect-output "^agents per env: 10 "
            -- env describe perimeter --config ${CMAKE_SOURCE_DIR}/configs/perimeter-fig3.2.toml)
cs_cli_test(cli_env_describe_bad ${bad} --expect-stderr "^counterswarm: error: .*unknown env 'warp'"
            -- env describe warp)
cs_cli_test(cli_env_describe_bad_key ${bad} --expect-stderr "^counterswarm: error: .*num_defendrs"
            -- env describe perimeter --set env.num_defendrs=3)

# Every preset in configs/ works with every verb that takes it (tiny budgets). A preset
# whose name matches no rule below stops the configure step, so none goes untested.
file(GLOB_RECURSE cs_presets CONFIGURE_DEPENDS RELATIVE ${CMAKE_SOURCE_DIR}/configs
     ${CMAKE_SOURCE_DIR}/configs/*.toml)
set(tiny_ppo --set ppo.num_envs=1 --set ppo.rollout_steps=8 --set ppo.minibatch_size=64
             --steps 8 --quiet)
foreach(preset ${cs_presets})
  set(file ${CMAKE_SOURCE_DIR}/configs/${preset})
  string(REGEX REPLACE "[/.]" "_" id "${preset}")
  set(out ${runs}/presets/${id})
  if(preset MATCHES "^perimeter-")
    # The env table alone (every perimeter verb reads [env]), a 1-episode random baseline
    # and one tiny PPO update with both trainers.
    cs_cli_test(cli_preset_${id}_env_describe --expect-output "^env perimeter$"
                -- env describe perimeter --config ${file})
    cs_cli_test(cli_preset_${id}_baselines --expect-output "^random +[0-9]"
                -- perimeter baselines --config ${file} --episodes 1 --baselines random)
    if(TARGET cs_rl_ppo)
      cs_cli_test(cli_preset_${id}_perimeter_train --out-dir ${out}-pt
                  --expect-file metrics.csv:metrics
                  -- perimeter train --config ${file} ${tiny_ppo} --out ${out}-pt)
      cs_cli_test(cli_preset_${id}_train --out-dir ${out}-t --expect-file metrics.csv:metrics
                  -- train --env perimeter --config ${file} ${tiny_ppo} --out ${out}-t)
    endif()
  elseif(preset MATCHES "^flight-")
    cs_cli_test(cli_preset_${id}_env_describe --expect-output "^env flight$"
                -- env describe flight --config ${file})
    if(TARGET cs_rl_ppo)
      cs_cli_test(cli_preset_${id}_train --out-dir ${out} --expect-file metrics.csv:metrics
                  -- train --config ${file} --set ppo.num_envs=2 --set ppo.rollout_steps=8
                     --set ppo.minibatch_size=16 --steps 16 --quiet --out ${out})
    endif()
  elseif(preset MATCHES "^formation-")
    cs_cli_test(cli_preset_${id}_formation_run --expect-output "N=10 seed=1: "
                --out-dir ${out}-run --expect-file replays/formation.json:replay=formation
                -- formation run --config ${file} --agents 10 --set max_rounds=20 --out ${out}-run)
    cs_cli_test(cli_preset_${id}_formation_bench --out-dir ${out}-bench
                --expect-file formation.csv:csv=model,agents
                -- formation bench --config ${file} --models full --agents 10 --trials 1
                   --set max_rounds=20 --out ${out}-bench)
  elseif(preset MATCHES "^fly-")
    cs_cli_test(cli_preset_${id}_fly --out-dir ${out} --expect-file replays/flight.json:replay=fly
                -- fly --settings ${file} --set fly.max_time_s=2 --out ${out})
  elseif(preset MATCHES "^dogfight-")
    if(TARGET cs_rl_league)
      cs_cli_test(cli_preset_${id}_dogfight_train --out-dir ${out}
                  --expect-file generations/g1/policy.ckpt:file
                  -- dogfight train --config ${file} --set league.generations=1
                     --set league.steps_per_generation=400 --set sac.learning_starts=100
                     --set sac.num_envs=2 --quiet --out ${out})
    endif()
  elseif(preset MATCHES "^missions/")
    cs_cli_test(cli_preset_${id}_fly --out-dir ${out} --expect-file replays/flight.json:replay=fly
                -- fly --mission ${file} --set fly.max_time_s=2 --out ${out})
  else()
    message(FATAL_ERROR "configs/${preset}: no verb known to take it; add a rule to "
                        "tests/apps/CMakeLists.txt (every preset is tested with its verbs)")
  endif()
endforeach()

# `counterswarm report` on the command line (report_cli_test.sh): bad input, exit status,
# atomic output, --png. It needs the viewer bundle, so like the viewer's own tests it is
# not registered when the viewer is not built (no node/npm; viewer/CMakeLists.txt).
if(CS_HAVE_VIEWER)
  add_test(NAME report_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_cli_test.sh
           $<TARGET_FILE:counterswarm> ${runs}/report-cli)
  set_tests_properties(report_cli PROPERTIES TIMEOUT 240)  # --png runs headless chromium 3 times
else()
  message(STATUS "tests/apps: no viewer build (node/npm missing); report_cli skipped")
endif()

# Every `counterswarm ...` example of README.md and docs/*.md, shrunk to a small budget,
# exits 0 (doc_examples.sh lists its shrink rules and the skipped examples with reasons).
if(TARGET cs_rl_ppo AND TARGET cs_world AND TARGET cs_env_formation)
  add_test(NAME doc_examples
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/doc_examples.sh $<TARGET_FILE:counterswarm>
                   ${CMAKE_SOURCE_DIR} ${runs}/doc-examples)
  set_tests_properties(doc_examples PROPERTIES TIMEOUT 600 LABELS slow)
endif()
