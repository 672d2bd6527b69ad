# Simulator tests. The repository root is found from this file so the paths hold in any build.
get_filename_component(ROAMER_SIM_REPO ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

roamer_test(test_sim
  SOURCES test_scenario_yaml.cpp test_drive.cpp test_imu_model.cpp test_lidar_odometry_model.cpp
          test_dataset.cpp test_calibration_error.cpp
  LIBS roamer_dataset_writer roamer_config_sim
  LABELS unit TIMEOUT 180)

roamer_test(test_sim_imu_integration
  SOURCES test_imu_integration.cpp
  LIBS roamer_sim roamer_config_sim
  LABELS accuracy TIMEOUT 120)

# The radar factor's state at a beam stamp (partial preintegration of the simulator's IMU) against
# the simulator's truth at that stamp: sample and stamp conventions agree.
roamer_test(test_sim_radar_state_timing
  SOURCES test_radar_state_timing.cpp
  LIBS roamer_sim roamer_config_sim roamer_estimation
  LABELS unit TIMEOUT 120)

# Dataset fixtures for every test that needs a drive: declare
#   set_tests_properties(<test> PROPERTIES FIXTURES_REQUIRED dataset_default_s1)
# and read ${CMAKE_BINARY_DIR}/datasets/default_s1 (see common/dataset/README.md).
foreach(spec default:1 default:2 twisty:1 lidar_degraded:1 miscalibrated:1)
  string(REPLACE ":" ";" parts ${spec})
  list(GET parts 0 scenario)
  list(GET parts 1 seed)
  set(name ${scenario}_s${seed})
  add_test(NAME dataset_generate_${name}
    COMMAND roamer_sim_tool --scenario ${ROAMER_SIM_REPO}/config/scenarios/${scenario}.yaml
            --vehicle ${ROAMER_SIM_REPO}/config/vehicle.yaml --seed ${seed}
            --out ${CMAKE_BINARY_DIR}/datasets/${name})
  set_tests_properties(dataset_generate_${name} PROPERTIES
    FIXTURES_SETUP dataset_${name} LABELS unit TIMEOUT 120)
endforeach()

roamer_test(test_sim_fixture_datasets
  SOURCES test_fixture_datasets.cpp
  LIBS roamer_dataset
  LABELS unit TIMEOUT 60)
set_tests_properties(test_sim_fixture_datasets PROPERTIES
  FIXTURES_REQUIRED "dataset_default_s1;dataset_default_s2;dataset_twisty_s1;dataset_lidar_degraded_s1")
