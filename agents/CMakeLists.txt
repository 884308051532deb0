# The agent processes: one skeleton (agents/common) and a tiny main per kind.
# The device seam (mhm_device) is agents/common/CMakeLists.txt, built without DDS.
add_library(mhm_agent STATIC common/src/agent_loop.cpp common/src/agent.cpp common/src/agent_main.cpp
  common/src/state_file.cpp)
target_include_directories(mhm_agent PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common/include)
target_link_libraries(mhm_agent PUBLIC mhm_wire mhm_sim_devices mhm_device Threads::Threads)
mhm_target(mhm_agent)

foreach(kind linear_element carousel player switching_matrix)
  add_executable(mhm_${kind} ${kind}/main.cpp)
  target_link_libraries(mhm_${kind} PRIVATE mhm_agent)
  mhm_target(mhm_${kind})
endforeach()
