# Command lines of every tool under tools/: --help exits 0, a bad option value is one clear line and
# a non-zero exit (no DDS: every case fails or ends in the parser, before a participant exists).
roamer_test(test_tool_cli SOURCES test_tool_cli.cpp LIBS roamer_test_support LABELS unit TIMEOUT 120)
add_dependencies(test_tool_cli roamer_offline roamer_radar_offline roamer_radar_eval roamer_eval_tool
  roamer_sim_tool roamer_beam_render roamer_topic roamer_record roamer_mcap_tool roamer_state_logger
  roamer_example_state_listener)
