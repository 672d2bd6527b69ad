# Radar DSP (common/radar), beam-file format (common/formats beam_file), radar YAML loader.
roamer_test(test_radar_dsp
  SOURCES test_cfar.cpp test_cfar_statistics.cpp test_beam_processor.cpp test_beam_validator.cpp
  LIBS roamer_radar LABELS unit)
roamer_benchmark(bench_radar_beam SOURCES bench_radar_beam.cpp LIBS roamer_radar)
roamer_test(test_beam_file SOURCES test_beam_file.cpp LIBS roamer_formats roamer_radar LABELS unit)
