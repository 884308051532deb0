# Simulator runs (label sim): theory, the lower bound, reproducibility, the CLI.
mhm_gtest(sim_theory_test LABEL sim SOURCES theory_test.cpp LIBS mhm_sim_simulation TIMEOUT 120)
mhm_gtest(sim_bound_test LABEL sim SOURCES bound_test.cpp LIBS mhm_sim_simulation TIMEOUT 120)
mhm_gtest(sim_run_test LABEL sim SOURCES run_test.cpp LIBS mhm_sim_simulation TIMEOUT 120)
target_compile_definitions(sim_run_test PRIVATE
  MHM_SIM_BIN="$<TARGET_FILE:mhm_sim>"
  MHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(sim_bound_test PRIVATE MHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(sim_run_test mhm_sim)
mhm_gtest(sim_rest_test LABEL sim SOURCES rest_test.cpp LIBS mhm_sim_simulation TIMEOUT 120)
target_compile_definitions(sim_rest_test PRIVATE MHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
