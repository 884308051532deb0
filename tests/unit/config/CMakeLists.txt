# Config loader, timing model and vocabulary of the manager core, plus the
# purity check that keeps manager/core free of middleware, threads and clocks.
mhm_gtest(mhm_config_test LABEL unit
  SOURCES config_test.cpp config_refusal_test.cpp timing_test.cpp types_test.cpp human_units_test.cpp
  LIBS mhm_core)
target_compile_definitions(mhm_config_test PRIVATE
  MHM_LAUNCH_DIR="${PROJECT_SOURCE_DIR}/launch")

mhm_gtest(mhm_core_purity_test LABEL unit
  SOURCES purity_test.cpp
  LIBS mhm_core)
target_compile_definitions(mhm_core_purity_test PRIVATE
  MHM_CORE_DIR="${PROJECT_SOURCE_DIR}/manager/core")
