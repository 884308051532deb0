# Integration tests: real processes over loopback DDS, each test on its own
# domain. tests/support starts and always stops them (ProcessGroup);
# support/ here stands up the whole plant (Plant).
if(TARGET mhm_manager AND TARGET mhm_linear_element)
  add_library(mhm_it_support STATIC support/plant_fixture.cpp)
  target_include_directories(mhm_it_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(mhm_it_support PUBLIC mhm_test_support mhm_client mhm_wire yaml-cpp)
  target_compile_definitions(mhm_it_support PUBLIC
    MHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MHM_MANAGER_BIN="$<TARGET_FILE:mhm_manager>"
    MHM_LINEAR_ELEMENT_BIN="$<TARGET_FILE:mhm_linear_element>"
    MHM_PLAYER_BIN="$<TARGET_FILE:mhm_player>"
    MHM_CAROUSEL_BIN="$<TARGET_FILE:mhm_carousel>"
    MHM_SWITCHING_MATRIX_BIN="$<TARGET_FILE:mhm_switching_matrix>")
  mhm_target(mhm_it_support)
  set(MHM_PLANT_BINARIES mhm_manager mhmctl mhm_linear_element mhm_player mhm_carousel mhm_switching_matrix)

  # A whole plant is 23 processes: on a small machine two at once starve
  # each other into timeouts, so tests that stand one up take turns.
  set(MHM_PLANT_LOCK RESOURCE_LOCK mhm_whole_plant)
  mhm_gtest(plant_test LABEL integration SOURCES plant_test.cpp LIBS mhm_it_support TIMEOUT 180
    PROPERTIES ${MHM_PLANT_LOCK})
  add_dependencies(plant_test ${MHM_PLANT_BINARIES})
  mhm_gtest(latency_test LABEL integration SOURCES latency_test.cpp LIBS mhm_it_support TIMEOUT 180
    PROPERTIES ${MHM_PLANT_LOCK})
  add_dependencies(latency_test ${MHM_PLANT_BINARIES})
  if(TARGET mhm_loadgen)
    mhm_gtest(loadgen_test LABEL integration SOURCES loadgen_test.cpp LIBS mhm_it_support TIMEOUT 180
      PROPERTIES ${MHM_PLANT_LOCK})
    target_compile_definitions(loadgen_test PRIVATE MHM_LOADGEN_BIN="$<TARGET_FILE:mhm_loadgen>")
    target_link_libraries(loadgen_test PRIVATE nlohmann_json::nlohmann_json)
    add_dependencies(loadgen_test ${MHM_PLANT_BINARIES} mhm_loadgen)
  endif()
endif()

# Agent processes and the launcher over loopback DDS.
if(TARGET mhm_linear_element AND TARGET mhm_launch)
  set(MHM_AGENT_BINARIES mhm_linear_element mhm_carousel mhm_player mhm_switching_matrix)
  mhm_gtest(agents_test LABEL integration TIMEOUT 60 SOURCES agents_test.cpp LIBS mhm_wire mhm_test_support)
  set(agent_tests agents_test)
  # The launcher's whole plant, with the manager, a load and mhmctl.
  if(TARGET mhm_it_support AND TARGET mhm_loadgen)
    mhm_gtest(agents_launch_test LABEL integration TIMEOUT 120 SOURCES agents_launch_test.cpp
      LIBS mhm_wire mhm_it_support PROPERTIES RESOURCE_LOCK mhm_whole_plant)
    add_dependencies(agents_launch_test mhm_manager mhm_loadgen mhmctl)
    list(APPEND agent_tests agents_launch_test)
    # The secured plant (launch/make-pki.sh) and the attacks it keeps out.
    # Label security, run only when asked (MHM_TEST_LABELS=security): the
    # secured start does not yet reach every agent in service every time
    # (docs/RESULTS.md, "Security").
    mhm_gtest(security_test LABEL security TIMEOUT 480 SOURCES security_test.cpp
      LIBS mhm_wire mhm_it_support PROPERTIES RESOURCE_LOCK mhm_whole_plant)
    target_compile_definitions(security_test PRIVATE MHM_MAKE_PKI="${PROJECT_SOURCE_DIR}/launch/make-pki.sh")
    add_dependencies(security_test mhm_manager mhm_loadgen mhmctl)
    list(APPEND agent_tests security_test)
  endif()
  foreach(t ${agent_tests})
    target_compile_definitions(${t} PRIVATE
      MHM_AGENTS_DIR="$<TARGET_FILE_DIR:mhm_linear_element>"
      MHM_LAUNCH_BIN="$<TARGET_FILE:mhm_launch>"
      MHM_PLANT_YAML="${PROJECT_SOURCE_DIR}/launch/plant.yaml")
    add_dependencies(${t} ${MHM_AGENT_BINARIES} mhm_launch)
  endforeach()
endif()
