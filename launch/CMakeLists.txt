# mhm_launch: the whole plant as separate processes (DESIGN.md section 2).
add_executable(mhm_launch src/main.cpp src/children.cpp src/plan.cpp src/compose.cpp)
target_link_libraries(mhm_launch PRIVATE mhm_wire mhm_sim_workloads)
mhm_target(mhm_launch)
