roamer_executable(roamer_sim_tool SOURCES main.cpp LIBS roamer_dataset_writer roamer_config_sim roamer_cli)
# The executable is called roamer_sim (the library target already has that name).
set_target_properties(roamer_sim_tool PROPERTIES OUTPUT_NAME roamer_sim)
