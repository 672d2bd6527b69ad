file(GLOB ROAMER_CAN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
roamer_test(test_can SOURCES ${ROAMER_CAN_TESTS} LIBS roamer_can roamer_config LABELS unit)
