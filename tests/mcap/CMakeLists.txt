roamer_test(test_mcap SOURCES test_mcap_layout.cpp test_mcap_roundtrip.cpp test_mcap_corrupt.cpp
  test_idl_resolve.cpp LIBS roamer_mcap LABELS unit)
