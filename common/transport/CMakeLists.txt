# The only library that links Fast DDS: participant from an XML profile, typed writers and readers.
roamer_library(roamer_transport
  SOURCES src/dds.cpp src/participant_profile.cpp src/topics.cpp
  PUBLIC_LIBS roamer_idl fastrtps fastcdr Threads::Threads)
target_compile_definitions(roamer_transport PRIVATE
  ROAMER_INSTALLED_PROFILES="${CMAKE_INSTALL_PREFIX}/${ROAMER_SHARE_INSTALL_DIR}/profiles/roamer_profiles.xml"
  ROAMER_SOURCE_PROFILES="${CMAKE_SOURCE_DIR}/deploy/profiles/roamer_profiles.xml")
