# mhm_gtest(NAME LABEL label SOURCES a.cpp b.cpp LIBS lib1 lib2 [TIMEOUT s] [PROPERTIES k v ...])
# A GoogleTest executable whose tests are registered one by one with ctest,
# labelled (unit, sim, integration, faults, compose) and time-limited.
function(mhm_gtest name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  mhm_target(${name})
  gtest_discover_tests(${name}
    PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT} ${T_PROPERTIES}
    DISCOVERY_TIMEOUT 60)
endfunction()
