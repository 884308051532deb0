# The store (manager/store) and the manager's restart and audit built on it.
mhm_gtest(store_test LABEL unit SOURCES store_test.cpp LIBS mhm_store mhm_core SQLite::SQLite3)
mhm_gtest(restart_test LABEL unit SOURCES restart_test.cpp LIBS mhm_store mhm_core)
target_include_directories(restart_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit/core)
target_include_directories(store_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit/core)
