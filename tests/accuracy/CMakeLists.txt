# Accuracy regressions on fixed-seed simulated drives: the offline runner's
# configurations checked for the paper's pattern with honest bounds. Datasets come from the
# simulator fixtures (tests/sim), radar passes from the fixtures below.
foreach(seed 1 2)
  add_test(NAME radar_pass_default_s${seed}
    COMMAND roamer_radar_offline --dataset ${CMAKE_BINARY_DIR}/datasets/default_s${seed}
            --out ${CMAKE_BINARY_DIR}/datasets/default_s${seed}/radar_velocity.log --threads 2)
  set_tests_properties(radar_pass_default_s${seed} PROPERTIES LABELS accuracy TIMEOUT 600
    FIXTURES_REQUIRED dataset_default_s${seed} FIXTURES_SETUP radar_default_s${seed})
  add_test(NAME accuracy_paper_pattern_s${seed}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/paper_pattern.py
            --build ${CMAKE_BINARY_DIR} --dataset ${CMAKE_BINARY_DIR}/datasets/default_s${seed}
            --out ${CMAKE_BINARY_DIR}/accuracy/default_s${seed})
  set_tests_properties(accuracy_paper_pattern_s${seed} PROPERTIES LABELS accuracy TIMEOUT 900
    FIXTURES_REQUIRED "dataset_default_s${seed};radar_default_s${seed}")
endforeach()
add_test(NAME radar_figures_default_s1
  COMMAND roamer_radar_eval --dataset ${CMAKE_BINARY_DIR}/datasets/default_s1
          --radar-log ${CMAKE_BINARY_DIR}/datasets/default_s1/radar_velocity.log
          --json ${CMAKE_BINARY_DIR}/accuracy/radar_default_s1.json)
set_tests_properties(radar_figures_default_s1 PROPERTIES LABELS accuracy TIMEOUT 300
  FIXTURES_REQUIRED "dataset_default_s1;radar_default_s1")

# Online radar calibration on the miscalibrated drive (calibration.py; README "Calibration").
add_test(NAME radar_pass_miscalibrated_s1
  COMMAND roamer_radar_offline --dataset ${CMAKE_BINARY_DIR}/datasets/miscalibrated_s1
          --out ${CMAKE_BINARY_DIR}/datasets/miscalibrated_s1/radar_velocity.log --threads 2)
set_tests_properties(radar_pass_miscalibrated_s1 PROPERTIES LABELS accuracy TIMEOUT 600
  FIXTURES_REQUIRED dataset_miscalibrated_s1 FIXTURES_SETUP radar_miscalibrated_s1)
add_test(NAME accuracy_online_calibration_s1
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/calibration.py --build ${CMAKE_BINARY_DIR}
          --calibrated ${CMAKE_BINARY_DIR}/datasets/default_s1
          --miscalibrated ${CMAKE_BINARY_DIR}/datasets/miscalibrated_s1
          --out ${CMAKE_BINARY_DIR}/accuracy/calibration_s1)
set_tests_properties(accuracy_online_calibration_s1 PROPERTIES LABELS accuracy TIMEOUT 900
  FIXTURES_REQUIRED "dataset_default_s1;radar_default_s1;dataset_miscalibrated_s1;radar_miscalibrated_s1")
