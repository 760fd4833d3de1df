# The CLI contract: --help, --version, unknown flags are errors.
add_test(NAME cli_help COMMAND counterswarm --help)
add_test(NAME cli_version COMMAND counterswarm --version)
set_tests_properties(cli_version PROPERTIES PASS_REGULAR_EXPRESSION "counterswarm [0-9]+\\.[0-9]+")
add_test(NAME cli_unknown_flag COMMAND counterswarm --no-such-flag)
set_tests_properties(cli_unknown_flag PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli_no_verb COMMAND counterswarm)
set_tests_properties(cli_no_verb PROPERTIES WILL_FAIL TRUE)
