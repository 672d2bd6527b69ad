roamer_test(test_config SOURCES test_param_reader.cpp LIBS roamer_config_core LABELS unit)
roamer_test(test_param_table SOURCES test_param_table.cpp LIBS roamer_config_core LABELS unit)
