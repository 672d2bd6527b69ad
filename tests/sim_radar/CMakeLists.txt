# Tests and benchmark of the radar scene and beam synthesis (common/sim/src/radar_*.cpp).
# They link roamer_sim (common/sim, whose glob takes src/radar_*.cpp). Until that target exists
# the radar sources are built here on their own (with world.cpp, which defines TerrainModel).
if(TARGET roamer_sim)
  set(ROAMER_SIM_RADAR_LIBS roamer_sim)
elseif(EXISTS ${CMAKE_SOURCE_DIR}/common/sim/src/world.cpp)
  roamer_library(roamer_sim_radar_interim SOURCES
    ${CMAKE_SOURCE_DIR}/common/sim/src/radar_scene.cpp
    ${CMAKE_SOURCE_DIR}/common/sim/src/radar_beam_synthesizer.cpp
    ${CMAKE_SOURCE_DIR}/common/sim/src/world.cpp
    PUBLIC_LIBS roamer_core)
  target_include_directories(roamer_sim_radar_interim PUBLIC ${CMAKE_SOURCE_DIR}/common/sim/include)
  set(ROAMER_SIM_RADAR_LIBS roamer_sim_radar_interim)
else()
  message(STATUS "tests/sim_radar: no roamer_sim yet, radar simulation tests skipped")
  return()
endif()

roamer_test(test_sim_radar
  SOURCES test_radar_scene.cpp test_beam_synthesizer.cpp
  LIBS ${ROAMER_SIM_RADAR_LIBS} Threads::Threads
  LABELS unit)
roamer_benchmark(bench_beam_synthesis SOURCES bench_beam_synthesis.cpp LIBS ${ROAMER_SIM_RADAR_LIBS})

# The YAML loader (common/config/src/radar_sim_yaml.cpp) lives in roamer_config_sim, which links
# roamer_sim: a separate executable so it never links the interim library beside roamer_sim.
roamer_test(test_radar_sim_yaml SOURCES test_radar_sim_yaml.cpp LIBS roamer_config_sim LABELS unit)
