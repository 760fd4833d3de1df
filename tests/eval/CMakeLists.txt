cs_test(NAME eval_wilson_interval SOURCES wilson_interval_test.cc DEPS cs_eval)
cs_test(NAME eval_perimeter_eval SOURCES perimeter_eval_test.cc DEPS cs_eval)
cs_test(NAME eval_learning_curves SOURCES learning_curves_test.cc DEPS cs_eval)
