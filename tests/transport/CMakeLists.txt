# Two processes exchange each topic type over loopback on a private domain.
roamer_executable(roamer_test_publisher SOURCES test_publisher.cpp LIBS roamer_transport NO_INSTALL)
roamer_test(test_transport_pubsub SOURCES test_pubsub.cpp
  LIBS roamer_transport roamer_test_support LABELS integration TIMEOUT 120)
add_dependencies(test_transport_pubsub roamer_test_publisher)
