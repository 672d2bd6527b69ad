# Estimation building blocks: preintegration, factors, pose manifold, marginalisation; and the
# fixed-lag smoother made of them.
roamer_test(test_estimation_factors
  SOURCES test_imu.cpp test_factors.cpp test_marginalization.cpp test_radar_calibration_factor.cpp
  LIBS roamer_estimation
  LABELS unit)
roamer_benchmark(bench_estimation_factors
  SOURCES bench_factors.cpp
  LIBS roamer_estimation)

# Fixed-lag smoother tests: helpers (unit), synthetic drives (unit: self-generated analytic
# trajectories, fixed seeds), benchmark. The dataset accuracy regressions are in tests/accuracy.
add_library(roamer_smoother_testsupport STATIC synthetic_drive.cpp harness.cpp)
target_include_directories(roamer_smoother_testsupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(roamer_smoother_testsupport PRIVATE ${ROAMER_WARNINGS})
target_link_libraries(roamer_smoother_testsupport PUBLIC roamer_estimation)

roamer_test(test_smoother_parts SOURCES test_smoother_parts.cpp test_smoother_seams.cpp test_smoother_block_solver.cpp
  LIBS roamer_smoother_testsupport roamer_config roamer_formats LABELS unit)
# The block solver is internal to roamer_estimation (src/smoother/): its cache is tested directly.
target_include_directories(test_smoother_parts PRIVATE ${PROJECT_SOURCE_DIR}/common/estimation/src)
roamer_test(test_smoother SOURCES test_smoother.cpp
  LIBS roamer_smoother_testsupport LABELS unit TIMEOUT 300)
roamer_test(test_smoother_calibration SOURCES test_smoother_calibration.cpp
  LIBS roamer_smoother_testsupport LABELS unit TIMEOUT 300)
roamer_test(test_smoother_status SOURCES test_smoother_status.cpp
  LIBS roamer_smoother_testsupport LABELS unit TIMEOUT 300)
roamer_benchmark(bench_smoother SOURCES bench_smoother.cpp LIBS roamer_smoother_testsupport)
