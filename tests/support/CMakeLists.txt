# Test support shared by integration tests: child processes that are always cleaned up.
add_library(roamer_test_support STATIC child_process.cpp)
target_include_directories(roamer_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(roamer_test_support PRIVATE ${ROAMER_WARNINGS})
target_compile_definitions(roamer_test_support PRIVATE ROAMER_BINARY_DIR="${CMAKE_BINARY_DIR}"
  ROAMER_DEPLOY_DIR="${CMAKE_SOURCE_DIR}/deploy")
