# Tests and benchmark of the radar scene and beam synthesis (common/sim/src/radar_*.cpp).
# Interim: the radar sources are built here with world.cpp until roamer_sim (common/sim) is
# committed and builds; then this links roamer_sim instead.
set(ROAMER_SIM_RADAR_SOURCES
  ${CMAKE_SOURCE_DIR}/common/sim/src/radar_scene.cpp
  ${CMAKE_SOURCE_DIR}/common/sim/src/radar_beam_synthesizer.cpp
  ${CMAKE_SOURCE_DIR}/common/sim/src/world.cpp)
roamer_library(roamer_sim_radar_interim SOURCES ${ROAMER_SIM_RADAR_SOURCES} PUBLIC_LIBS roamer_core)
target_include_directories(roamer_sim_radar_interim PUBLIC ${CMAKE_SOURCE_DIR}/common/sim/include)
set(ROAMER_SIM_RADAR_LIBS roamer_sim_radar_interim)

roamer_test(test_sim_radar
  SOURCES test_radar_scene.cpp test_beam_synthesizer.cpp
  LIBS ${ROAMER_SIM_RADAR_LIBS} Threads::Threads
  LABELS unit)
roamer_benchmark(bench_beam_synthesis SOURCES bench_beam_synthesis.cpp LIBS ${ROAMER_SIM_RADAR_LIBS})
