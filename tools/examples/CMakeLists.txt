# What a planner or controller writes against roamer/state (see README "Using the state").
roamer_executable(roamer_example_state_listener SOURCES state_listener.cpp LIBS roamer_transport roamer_cli)
