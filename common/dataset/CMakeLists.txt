# roamer_dataset: the dataset folder of a simulated (or recorded) drive: manifest, verification
# (sizes and FNV-1a-64 checksums), truth velocity CSV. Readers only need this target.
roamer_library(roamer_dataset
  SOURCES src/checksum.cpp src/manifest.cpp src/dataset.cpp src/truth_velocity.cpp src/radar_points.cpp
  PUBLIC_LIBS roamer_core roamer_formats
  PRIVATE_LIBS yaml-cpp)
# roamer_dataset_writer: runs the simulator models and writes a dataset folder (tools/sim).
roamer_library(roamer_dataset_writer
  SOURCES src/writer.cpp
  PUBLIC_LIBS roamer_dataset roamer_sim roamer_can)
