# Simulator building blocks: engine, devices, workloads (label unit).
mhm_gtest(sim_engine_test LABEL unit SOURCES engine_test.cpp LIBS mhm_sim_engine TIMEOUT 30)
mhm_gtest(sim_devices_test LABEL unit SOURCES devices_test.cpp LIBS mhm_sim_devices TIMEOUT 30)
mhm_gtest(sim_workload_test LABEL unit SOURCES workload_test.cpp clientele_test.cpp LIBS mhm_sim_workloads TIMEOUT 30)
target_compile_definitions(sim_workload_test PRIVATE
  MHM_WORKLOADS_DIR="${PROJECT_SOURCE_DIR}/sim/workloads")
if(TARGET mhm_sim_simulation)
  mhm_gtest(sim_lower_bound_test LABEL unit SOURCES lower_bound_test.cpp LIBS mhm_sim_simulation TIMEOUT 30)
endif()
