# The DDS adapter driven by hand (no participant, no process): label unit.
mhm_gtest(adapter_test LABEL unit SOURCES adapter_test.cpp LIBS mhm_manager_dds TIMEOUT 30)
target_include_directories(adapter_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit/store)
mhm_gtest(agent_directory_test LABEL unit SOURCES agent_directory_test.cpp LIBS mhm_manager_dds TIMEOUT 30)
