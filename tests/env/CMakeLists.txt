# One folder per env, mirroring src/counterswarm/env/ (same list as there).
cs_add_modules(formation perimeter)
