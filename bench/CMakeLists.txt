# Google Benchmark targets. One command builds and runs them all:
#   cmake --build build --target run_benchmarks
# (or build mhm_bench and run build/bin/mhm_bench).
add_executable(mhm_bench planner_bench.cpp simulator_bench.cpp store_bench.cpp)
target_link_libraries(mhm_bench PRIVATE mhm_sim_simulation mhm_store benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(mhm_bench PRIVATE MHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mhm_target(mhm_bench)
add_custom_target(run_benchmarks COMMAND mhm_bench DEPENDS mhm_bench USES_TERMINAL
  COMMENT "Running the planner and simulator benchmarks")
