# Config loader, timing model and vocabulary of the manager core, plus the
# purity check that keeps manager/core free of middleware, threads and clocks.
foreach(t config_test config_refusal_test timing_test types_test human_units_test)
  mhm_gtest(${t} LABEL unit SOURCES ${t}.cpp LIBS mhm_core)
  target_compile_definitions(${t} PRIVATE MHM_LAUNCH_DIR="${PROJECT_SOURCE_DIR}/launch")
endforeach()

mhm_gtest(purity_test LABEL unit SOURCES purity_test.cpp LIBS mhm_core)
target_compile_definitions(purity_test PRIVATE MHM_CORE_DIR="${PROJECT_SOURCE_DIR}/manager/core")
