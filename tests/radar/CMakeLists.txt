# Radar DSP (common/radar), beam-file format (common/formats beam_file), radar YAML loader.
roamer_test(test_radar_dsp
  SOURCES test_cfar.cpp test_cfar_statistics.cpp test_beam_processor.cpp test_beam_validator.cpp
  LIBS roamer_radar LABELS unit)
roamer_benchmark(bench_radar_beam SOURCES bench_radar_beam.cpp LIBS roamer_radar)
roamer_test(test_beam_file SOURCES test_beam_file.cpp LIBS roamer_formats roamer_radar LABELS unit)
roamer_test(test_radar_yaml SOURCES test_radar_yaml.cpp LIBS roamer_config_radar LABELS unit)
roamer_test(test_radar_sources SOURCES test_beam_sources.cpp LIBS roamer_radar_sources LABELS unit)
roamer_test(test_radar_sim_accuracy SOURCES test_radar_sim_accuracy.cpp
  LIBS roamer_radar_sources roamer_config_radar LABELS accuracy TIMEOUT 300)
set_tests_properties(test_radar_sim_accuracy PROPERTIES FIXTURES_REQUIRED dataset_default_s1)
# Point-cloud radar front-end against the simulator's point-cloud radar model.
roamer_test(test_pointcloud_ego_velocity SOURCES test_pointcloud_ego_velocity.cpp LIBS roamer_radar roamer_sim LABELS unit)
roamer_test(test_pointcloud_source SOURCES test_pointcloud_source.cpp LIBS roamer_radar_sources roamer_dataset LABELS unit)
set_tests_properties(test_pointcloud_source PROPERTIES FIXTURES_REQUIRED dataset_default_s1)
