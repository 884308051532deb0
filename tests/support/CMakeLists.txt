# The one test support library (mhm_test_support): process groups that never
# outlive a test, `eventually`, log reading, commands and mhmctl run to their
# end, and a domain of each test's own. Tests of real processes link it.
add_library(mhm_test_support STATIC process_group.cpp logs.cpp)
target_include_directories(mhm_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# A process that does not end cleanly when stopped fails the running test.
target_link_libraries(mhm_test_support PRIVATE GTest::gtest)
if(TARGET mhmctl)
  target_compile_definitions(mhm_test_support PRIVATE MHM_MHMCTL_BIN="$<TARGET_FILE:mhmctl>")
endif()
mhm_target(mhm_test_support)
# Its own test: how it judges the ends of what it stops (shell children, no DDS).
mhm_gtest(process_group_test LABEL unit SOURCES process_group_test.cpp LIBS mhm_test_support)
# A client with the plant's type names and unbounded strings (foreign/).
add_subdirectory(foreign)
