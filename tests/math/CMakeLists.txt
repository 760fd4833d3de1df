cs_test(NAME math_rotations SOURCES rotations_test.cc DEPS cs_math)
