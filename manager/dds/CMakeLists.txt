# mhm_manager_dds: the DDS adapter around the manager core, a library so the
# tests link all of it; mhm_manager: its thin main.
find_package(spdlog REQUIRED)

# The request numbering and roles shared with the clients, without the adapter itself.
add_library(mhm_manager_protocol STATIC src/protocol.cpp)
target_include_directories(mhm_manager_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mhm_manager_protocol PUBLIC mhm_wire)
mhm_target(mhm_manager_protocol)

add_library(mhm_manager_dds STATIC
  src/agent_directory.cpp src/request_handler.cpp src/manager_service.cpp src/snapshot.cpp src/manager_node.cpp
  src/store_bridge.cpp src/service_store.cpp src/latency.cpp src/reply_book.cpp)
target_include_directories(mhm_manager_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mhm_manager_dds PUBLIC mhm_manager_protocol mhm_core mhm_store mhm_wire spdlog::spdlog Threads::Threads)
mhm_target(mhm_manager_dds)

add_executable(mhm_manager src/main.cpp)
target_link_libraries(mhm_manager PRIVATE mhm_manager_dds)
mhm_target(mhm_manager)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../clients/CMakeLists.txt)
  add_subdirectory(../clients ${CMAKE_CURRENT_BINARY_DIR}/clients)
endif()
