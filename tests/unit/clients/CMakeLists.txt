# mhm_loadgen's parts without DDS: the wait histogram's accuracy and the
# posts it takes from a workload (label unit).
if(TARGET mhm_loadgen_core)
  foreach(t wait_histogram_test load_setup_test)
    mhm_gtest(${t} LABEL unit SOURCES ${t}.cpp LIBS mhm_loadgen_core TIMEOUT 30)
  endforeach()
endif()
