# Recording and replay of DDS topics as MCAP: roamer_record (subscribe, write) and roamer_mcap
# (info, replay). The topic table and the CDR codec live in a small library so that tests can use
# them without starting DDS.
set(ROAMER_IDL_DIR ${CMAKE_SOURCE_DIR}/idl)
file(GLOB ROAMER_IDL_TEXTS CONFIGURE_DEPENDS ${ROAMER_IDL_DIR}/*.idl)
set(ROAMER_IDL_EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/idl_embedded.cpp)
add_custom_command(
  OUTPUT ${ROAMER_IDL_EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DIDL_DIR=${ROAMER_IDL_DIR} -DOUT=${ROAMER_IDL_EMBEDDED}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_idl.cmake
  DEPENDS ${ROAMER_IDL_TEXTS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_idl.cmake
  COMMENT "Embedding IDL texts for MCAP schemas"
  VERBATIM)

roamer_library(roamer_record_topics
  SOURCES topic_registry.cpp ${ROAMER_IDL_EMBEDDED}
  PUBLIC_LIBS roamer_mcap roamer_transport)
target_include_directories(roamer_record_topics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

roamer_executable(roamer_record SOURCES record_main.cpp LIBS roamer_record_topics roamer_cli)
# The library target is already called roamer_mcap; the binary keeps the name users type.
roamer_executable(roamer_mcap_tool SOURCES mcap_main.cpp LIBS roamer_record_topics roamer_cli)
set_target_properties(roamer_mcap_tool PROPERTIES OUTPUT_NAME roamer_mcap)
