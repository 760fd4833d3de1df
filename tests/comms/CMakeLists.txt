cs_test(NAME comms_pdr SOURCES pdr_test.cc DEPS cs_comms)
cs_test(NAME comms_radio_config SOURCES radio_config_test.cc DEPS cs_comms)
cs_test(NAME comms_radio_model SOURCES radio_model_test.cc DEPS cs_comms)
