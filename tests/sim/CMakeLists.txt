# Simulator runs (label sim): theory, the lower bound, reproducibility, the CLI.
mhm_gtest(sim_theory_test LABEL sim SOURCES sim_theory_test.cpp LIBS mhm_sim_simulation TIMEOUT 120)
mhm_gtest(sim_bound_test LABEL sim SOURCES sim_bound_test.cpp LIBS mhm_sim_simulation TIMEOUT 120)
mhm_gtest(sim_run_test LABEL sim SOURCES sim_run_test.cpp LIBS mhm_sim_simulation TIMEOUT 120)
target_compile_definitions(sim_run_test PRIVATE
  MHM_SIM_BIN="$<TARGET_FILE:mhm_sim>"
  MHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(sim_bound_test PRIVATE MHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(sim_run_test mhm_sim)
mhm_gtest(sim_rest_test LABEL sim SOURCES sim_rest_test.cpp LIBS mhm_sim_simulation TIMEOUT 120)
target_compile_definitions(sim_rest_test PRIVATE MHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The simulator's output for a fixed set of runs, byte for byte (golden_test.sh says how to regenerate it).
add_test(NAME sim_golden_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden_test.sh $<TARGET_FILE:mhm_sim>)
set_tests_properties(sim_golden_test PROPERTIES LABELS sim TIMEOUT 300)
