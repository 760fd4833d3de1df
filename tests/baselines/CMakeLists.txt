cs_test(NAME baselines_assignment SOURCES assignment_test.cc DEPS cs_baselines)
cs_test(NAME baselines_dogfight_pilot SOURCES dogfight_pilot_test.cc DEPS cs_baselines cs_test_allocation_counter)
cs_test(NAME baselines_intercept SOURCES intercept_test.cc DEPS cs_baselines)
cs_test(NAME baselines_perimeter SOURCES perimeter_baselines_test.cc DEPS cs_baselines)
