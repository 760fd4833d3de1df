# The CLI contract: --help, --version, unknown flags are errors.
add_test(NAME cli_help COMMAND counterswarm --help)
add_test(NAME cli_version COMMAND counterswarm --version)
set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "counterswarm [0-9]+\\.[0-9]+")
add_test(NAME cli_unknown_flag COMMAND counterswarm --no-such-flag)
set_tests_properties(cli_unknown_flag PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli_no_verb COMMAND counterswarm)
set_tests_properties(cli_no_verb PROPERTIES WILL_FAIL TRUE)
# `counterswarm fly` (docs/fly.md): the default mission with two drones completes without
# crashes; the committed example files load; bad settings are clear errors (exit 2).
if(TARGET cs_world)
  add_test(NAME cli_fly_default
           COMMAND counterswarm fly --drones 2 --out ${CMAKE_BINARY_DIR}/test-runs/fly-default)
  set_tests_properties(cli_fly_default PROPERTIES
                       PASS_REGULAR_EXPRESSION "mission completed: all drones"
                       FAIL_REGULAR_EXPRESSION "error")
  add_test(NAME cli_fly_example_files
           COMMAND counterswarm fly --settings ${CMAKE_SOURCE_DIR}/configs/fly-default.toml
                   --mission ${CMAKE_SOURCE_DIR}/configs/missions/square.toml --camera
                   --set fly.camera_every_s=10 --out ${CMAKE_BINARY_DIR}/test-runs/fly-files)
  set_tests_properties(cli_fly_example_files PROPERTIES
                       PASS_REGULAR_EXPRESSION "mission completed: all drones.*camera: [0-9]+ PNG")
  add_test(NAME cli_fly_bad_key
           COMMAND counterswarm fly --set map.num_blokcs=3 --out ${CMAKE_BINARY_DIR}/test-runs/fly-bad)
  set_tests_properties(cli_fly_bad_key PROPERTIES
                       PASS_REGULAR_EXPRESSION "error: .*map.num_blokcs")
endif()
if(TARGET cs_world)
  add_test(NAME cli_fly_survey
           COMMAND counterswarm fly --mission ${CMAKE_SOURCE_DIR}/configs/missions/survey.toml
                   --drones 3 --threads 2 --out ${CMAKE_BINARY_DIR}/test-runs/fly-survey)
  set_tests_properties(cli_fly_survey PROPERTIES
                       PASS_REGULAR_EXPRESSION "mission completed: all drones")
endif()

# Perimeter and formation verbs end to end (tiny budgets; each a few seconds).
if(TARGET cs_baselines)
  add_test(NAME cli_perimeter_baselines
           COMMAND counterswarm perimeter baselines --episodes 20 --seed 3)
  set_tests_properties(cli_perimeter_baselines PROPERTIES PASS_REGULAR_EXPRESSION "greedy")
  add_test(NAME cli_perimeter_baselines_bad COMMAND counterswarm perimeter baselines --attackers 0)
  set_tests_properties(cli_perimeter_baselines_bad PROPERTIES
                       PASS_REGULAR_EXPRESSION "error: .*attackers")
endif()
if(TARGET cs_env_formation)
  add_test(NAME cli_formation_run
           COMMAND counterswarm formation run --model disk:10 --agents 25 --seed 2
                   --out ${CMAKE_BINARY_DIR}/test-runs/formation-run)
  add_test(NAME cli_formation_bad_model
           COMMAND counterswarm formation run --model nosuchradio --out ${CMAKE_BINARY_DIR}/test-runs/formation-bad)
  set_tests_properties(cli_formation_bad_model PROPERTIES PASS_REGULAR_EXPRESSION "error: .*nosuchradio")
endif()
if(TARGET cs_rl_ppo)
  # train (2 v 2, a few thousand env steps) -> eval at other sizes and under radio models.
  set(cs_ppo_run ${CMAKE_BINARY_DIR}/test-runs/perimeter-train)
  add_test(NAME cli_perimeter_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${cs_ppo_run})
  set_tests_properties(cli_perimeter_clean PROPERTIES FIXTURES_SETUP perimeter_clean)
  add_test(NAME cli_perimeter_train
           COMMAND counterswarm perimeter train --embedding mean --defenders 2 --attackers 2
                   --steps 4096 --seed 1 --quiet --out ${cs_ppo_run})
  set_tests_properties(cli_perimeter_train PROPERTIES FIXTURES_REQUIRED perimeter_clean
                       FIXTURES_SETUP perimeter_run)
  add_test(NAME cli_perimeter_eval
           COMMAND counterswarm perimeter eval ${cs_ppo_run} --episodes 4 --sizes 3
                   --radios full,disk:3 --replays 1 --no-sampled)
  set_tests_properties(cli_perimeter_eval PROPERTIES FIXTURES_REQUIRED perimeter_run
                       PASS_REGULAR_EXPRESSION "radio disk:3")
  add_test(NAME cli_perimeter_eval_bad_radio
           COMMAND counterswarm perimeter eval ${cs_ppo_run} --radios warp_drive)
  set_tests_properties(cli_perimeter_eval_bad_radio PROPERTIES FIXTURES_REQUIRED perimeter_run
                       PASS_REGULAR_EXPRESSION "error: .*warp_drive")
  add_test(NAME cli_perimeter_train_exists
           COMMAND counterswarm perimeter train --embedding mean --defenders 2 --attackers 2
                   --steps 4096 --out ${cs_ppo_run})
  set_tests_properties(cli_perimeter_train_exists PROPERTIES FIXTURES_REQUIRED perimeter_run
                       PASS_REGULAR_EXPRESSION "already holds a run")
endif()
