# Installs Fast DDS XML profiles and systemd units.
file(GLOB ROAMER_PROFILES ${CMAKE_CURRENT_SOURCE_DIR}/profiles/*.xml)
install(FILES ${ROAMER_PROFILES} DESTINATION ${ROAMER_SHARE_INSTALL_DIR}/profiles)
file(GLOB ROAMER_UNITS ${CMAKE_CURRENT_SOURCE_DIR}/systemd/*.service ${CMAKE_CURRENT_SOURCE_DIR}/systemd/*.target)
install(FILES ${ROAMER_UNITS} DESTINATION lib/systemd/system)
