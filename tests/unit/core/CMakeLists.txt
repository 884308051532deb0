# Unit tests of the manager core: one mhm_gtest per test file.
mhm_gtest(statistics_test LABEL unit SOURCES statistics_test.cpp LIBS mhm_core)
mhm_gtest(users_test LABEL unit SOURCES users_test.cpp LIBS mhm_core)
mhm_gtest(housekeeper_test LABEL unit SOURCES housekeeper_test.cpp LIBS mhm_core)
mhm_gtest(planner_test LABEL unit SOURCES planner_test.cpp LIBS mhm_core)
mhm_gtest(manager_test LABEL unit SOURCES manager_test.cpp LIBS mhm_core)
mhm_gtest(net_test LABEL unit SOURCES net_test.cpp LIBS mhm_core)
mhm_gtest(housekeeping_day_test LABEL unit SOURCES housekeeping_day_test.cpp LIBS mhm_core)
mhm_gtest(mirror_test LABEL unit SOURCES mirror_test.cpp LIBS mhm_core)
