# roamer_cli: the command-line conventions every tool shares (CLI11, header-only; Debian
# libcli11-dev) and nlohmann-json for the JSON the tools write and read (nlohmann-json3-dev).
add_library(roamer_cli INTERFACE)
target_include_directories(roamer_cli INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(roamer_cli INTERFACE CLI11::CLI11 nlohmann_json::nlohmann_json)
