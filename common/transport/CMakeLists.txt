# The only library that links Fast DDS: participant from an XML profile, typed writers and readers;
# OpenSSL checks DDS-Security identity files before a secure participant is created.
find_package(OpenSSL REQUIRED)
roamer_library(roamer_transport
  SOURCES src/dds.cpp src/participant_profile.cpp src/security.cpp src/topics.cpp
  PUBLIC_LIBS roamer_core roamer_idl roamer_ros2_idl fastrtps fastcdr Threads::Threads
  PRIVATE_LIBS OpenSSL::Crypto)
target_compile_definitions(roamer_transport PRIVATE
  ROAMER_INSTALLED_PROFILES="${CMAKE_INSTALL_PREFIX}/${ROAMER_SHARE_INSTALL_DIR}/profiles/roamer_profiles.xml"
  ROAMER_SOURCE_PROFILES="${CMAKE_SOURCE_DIR}/deploy/profiles/roamer_profiles.xml")
