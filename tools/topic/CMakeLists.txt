roamer_executable(roamer_topic SOURCES main.cpp printers.cpp LIBS roamer_transport roamer_cli)
