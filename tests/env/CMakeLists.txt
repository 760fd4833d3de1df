# One folder per env, mirroring src/counterswarm/env/ (same list as there; the registry is
# tested by tests/env/core's conformance suite).
cs_add_modules(core formation perimeter flight dogfight)
