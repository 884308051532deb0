# The DDS adapter driven by hand (no participant, no process): label unit.
# (tests/ is added after manager/, so the helper is included here too.)
include(GoogleTest)
include(MhmTests)
mhm_gtest(manager_dds_test LABEL unit SOURCES adapter_test.cpp LIBS mhm_manager_dds TIMEOUT 30)
mhm_gtest(agent_directory_test LABEL unit SOURCES agent_directory_test.cpp LIBS mhm_manager_dds TIMEOUT 30)
