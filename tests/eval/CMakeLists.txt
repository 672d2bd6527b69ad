# Evaluation library (hand-made trajectories with known errors) and the roamer_eval tool.
roamer_test(test_eval SOURCES test_eval_metrics.cpp test_eval_tool.cpp LIBS roamer_eval nlohmann_json::nlohmann_json LABELS unit)
add_dependencies(test_eval roamer_eval_tool)
