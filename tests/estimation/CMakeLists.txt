# Estimation building blocks: preintegration, factors, pose manifold, marginalisation.
roamer_test(test_estimation_factors
  SOURCES test_imu.cpp test_factors.cpp test_marginalization.cpp
  LIBS roamer_estimation
  LABELS unit)
