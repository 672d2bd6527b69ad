roamer_test(test_core SOURCES test_lie.cpp test_radar_geometry.cpp LIBS roamer_core LABELS unit)
