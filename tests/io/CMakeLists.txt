cs_test(NAME io_atomic_file SOURCES atomic_file_test.cc DEPS cs_io)
cs_test(NAME io_metrics_csv SOURCES metrics_csv_test.cc DEPS cs_io)
cs_test(NAME io_replay SOURCES replay_test.cc DEPS cs_io)
cs_test(NAME io_run_dir SOURCES run_dir_test.cc DEPS cs_io)
