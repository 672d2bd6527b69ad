# Two processes exchange each topic type over loopback on a private domain.
roamer_executable(roamer_test_publisher SOURCES test_publisher.cpp LIBS roamer_transport NO_INSTALL)
roamer_test(test_transport_pubsub SOURCES test_pubsub.cpp
  LIBS roamer_transport roamer_test_support LABELS integration TIMEOUT 120)
add_dependencies(test_transport_pubsub roamer_test_publisher)
# Participant profile selection (ROAMER_DDS_PROFILE) and the site values applied to it; reads the
# deploy/profiles XML, creates no participant.
roamer_test(test_participant_profile SOURCES test_participant_profile.cpp LIBS roamer_transport LABELS unit TIMEOUT 60)
