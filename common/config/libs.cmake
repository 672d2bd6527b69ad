# Core libraries whose Params structs the loaders in src/ fill. Add yours here.
target_link_libraries(roamer_config PUBLIC roamer_lidar)
target_link_libraries(roamer_config PUBLIC roamer_estimation)
target_link_libraries(roamer_config PUBLIC roamer_sim)
target_link_libraries(roamer_config PUBLIC roamer_can)
target_link_libraries(roamer_config PUBLIC roamer_radar)
