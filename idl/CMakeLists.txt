# mhm_idl: type support generated from idl/*.idl at build time (never
# committed), compiled without our warnings. mhm_wire: topics, QoS, the Node,
# core <-> wire conversions, the shared command-line flags and shutdown signals.
file(GLOB MHM_IDL_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.idl)
fastdds_generate(MHM_IDL_SOURCES ${MHM_IDL_FILES})
add_library(mhm_idl STATIC ${MHM_IDL_SOURCES})
target_include_directories(mhm_idl SYSTEM PUBLIC ${FASTDDS_GENERATED_DIR})
target_link_libraries(mhm_idl PUBLIC fastrtps fastcdr)
set_target_properties(mhm_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(mhm_wire STATIC src/qos.cpp src/node.cpp src/convert.cpp src/agent_status.cpp src/cli.cpp
  src/partitions.cpp src/signals.cpp)
target_include_directories(mhm_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mhm_wire PUBLIC mhm_idl mhm_core CLI11::CLI11)
mhm_target(mhm_wire)
