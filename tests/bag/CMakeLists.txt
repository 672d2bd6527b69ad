roamer_test(test_bag SOURCES test_msg_codec.cpp test_bag_files.cpp LIBS roamer_bag roamer_mcap LABELS unit)
