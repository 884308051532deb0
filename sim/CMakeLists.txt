# mhm_sim: the plant in virtual time (DESIGN.md section 6).
#  mhm_sim_engine     discrete-event engine (event set, engine, pacing)
#  mhm_sim_devices    simulated devices over the physical truth (also used by agents/)
#  mhm_sim_workloads  workload files, arrival traces and the clientele
#  mhm_sim_simulation the manager core wired to devices and users; the lower bound
#  mhm_sim            the command line (run, sweep)

add_library(mhm_sim_engine STATIC engine/src/engine.cpp)
target_include_directories(mhm_sim_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/engine/include)
target_link_libraries(mhm_sim_engine PUBLIC mhm_core)
mhm_target(mhm_sim_engine)

add_library(mhm_sim_devices STATIC devices/src/devices.cpp)
target_include_directories(mhm_sim_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/devices/include)
target_link_libraries(mhm_sim_devices PUBLIC mhm_device)
mhm_target(mhm_sim_devices)

add_library(mhm_sim_workloads STATIC workloads/src/workload.cpp workloads/src/arrivals.cpp
  workloads/src/clientele.cpp)
target_include_directories(mhm_sim_workloads PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/workloads/include)
target_link_libraries(mhm_sim_workloads PUBLIC mhm_core yaml-cpp)
mhm_target(mhm_sim_workloads)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/simulation/src/simulation.cpp)
  add_library(mhm_sim_simulation STATIC
    simulation/src/simulation.cpp simulation/src/lower_bound.cpp simulation/src/report.cpp
    simulation/src/sweep.cpp)
  target_include_directories(mhm_sim_simulation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/simulation/include)
  target_link_libraries(mhm_sim_simulation
    PUBLIC mhm_sim_engine mhm_sim_devices mhm_sim_workloads nlohmann_json::nlohmann_json
    PRIVATE Threads::Threads)
  mhm_target(mhm_sim_simulation)

  add_executable(mhm_sim app/main.cpp)
  target_link_libraries(mhm_sim PRIVATE mhm_sim_simulation CLI11::CLI11)
  mhm_target(mhm_sim)
endif()
