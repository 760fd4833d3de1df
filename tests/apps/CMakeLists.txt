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
