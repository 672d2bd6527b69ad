# Evaluation: association, APE, RPE (evo's definitions), body-frame velocity errors, JSON.
roamer_library(roamer_eval
  SOURCES src/velocity_csv.cpp src/metrics.cpp src/evaluate.cpp
  PUBLIC_LIBS roamer_core roamer_formats
  PRIVATE_LIBS nlohmann_json::nlohmann_json)
