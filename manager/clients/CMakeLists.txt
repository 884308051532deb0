# The manager's clients: mhm_client (the request/reply side over DDS, also
# linked by the integration tests), mhmctl and mhm_loadgen.
add_library(mhm_client STATIC src/manager_client.cpp)
target_include_directories(mhm_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mhm_client PUBLIC mhm_manager_protocol mhm_wire Threads::Threads)
mhm_target(mhm_client)

add_executable(mhmctl src/mhmctl.cpp)
target_link_libraries(mhmctl PRIVATE mhm_client nlohmann_json::nlohmann_json)
mhm_target(mhmctl)

# The load generator's parts without DDS (its waits, its posts), so unit
# tests link them; the main drives them over mhm_client.
add_library(mhm_loadgen_core STATIC src/wait_histogram.cpp src/load_setup.cpp)
target_include_directories(mhm_loadgen_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mhm_loadgen_core PUBLIC mhm_sim_workloads)
mhm_target(mhm_loadgen_core)

add_executable(mhm_loadgen src/mhm_loadgen.cpp)
target_link_libraries(mhm_loadgen PRIVATE mhm_client mhm_loadgen_core nlohmann_json::nlohmann_json)
mhm_target(mhm_loadgen)
