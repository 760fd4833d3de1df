cs_test(NAME env_formation_line_fit SOURCES line_fit_test.cc DEPS cs_env_formation)
cs_test(NAME env_formation_formation SOURCES formation_test.cc DEPS cs_env_formation)
cs_test(NAME env_formation_grid SOURCES formation_grid_test.cc DEPS cs_env_formation)
