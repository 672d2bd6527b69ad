# Estimation building blocks: preintegration, factors, pose manifold, marginalisation.
roamer_test(test_estimation_factors
  SOURCES test_imu.cpp test_factors.cpp test_marginalization.cpp
  LIBS roamer_estimation
  LABELS unit)
roamer_benchmark(bench_estimation_factors
  SOURCES bench_factors.cpp
  LIBS roamer_estimation)
