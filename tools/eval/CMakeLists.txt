# roamer_eval (the executable; the target is roamer_eval_tool because roamer_eval is the library).
roamer_executable(roamer_eval_tool SOURCES main.cpp LIBS roamer_eval roamer_cli)
set_target_properties(roamer_eval_tool PROPERTIES OUTPUT_NAME roamer_eval)
