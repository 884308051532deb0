# mhm_foreign_client: a client of the plant built only from idl/WIRE.md and
# its own IDL (mhm_foreign.idl: the plant's type names, unbounded strings),
# as on another vendor's DDS. It links none of mhm, so its types can carry
# the plant's names. The attack tests (tests/faults) run it. Its generated
# type support is compiled without our warnings, as idl/'s is.
fastdds_generate(MHM_FOREIGN_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mhm_foreign.idl)
add_library(mhm_foreign_idl STATIC ${MHM_FOREIGN_SOURCES})
target_include_directories(mhm_foreign_idl SYSTEM PUBLIC ${FASTDDS_GENERATED_DIR})
target_link_libraries(mhm_foreign_idl PUBLIC fastrtps fastcdr)
add_executable(mhm_foreign_client foreign_client.cpp)
target_link_libraries(mhm_foreign_client PRIVATE mhm_foreign_idl)
mhm_target(mhm_foreign_client)
