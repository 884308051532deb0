# mhm_launch: the whole plant as separate processes (DESIGN.md section 2).
add_executable(mhm_launch src/main.cpp src/children.cpp src/plan.cpp src/compose.cpp src/pki.cpp)
target_link_libraries(mhm_launch PRIVATE mhm_wire mhm_manager_protocol mhm_sim_workloads)
mhm_target(mhm_launch)
