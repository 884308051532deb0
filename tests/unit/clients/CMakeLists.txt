# mhm_loadgen's parts without DDS: the wait histogram's accuracy and the
# posts it takes from a workload (label unit).
if(TARGET mhm_loadgen_core)
  mhm_gtest(mhm_loadgen_core_test LABEL unit SOURCES wait_histogram_test.cpp load_setup_test.cpp
    LIBS mhm_loadgen_core TIMEOUT 30)
endif()
