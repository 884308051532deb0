# Fault tests, label `faults`: real processes on a domain of each
# test's own (tests/integration/support), every process stopped even on
# failure; and an overload run of the simulator.
if(TARGET mhm_it_support)
  set(plant_binaries mhm_manager mhmctl mhm_linear_element mhm_player mhm_carousel mhm_switching_matrix)
  foreach(t manager_restart_test agent_fault_test hostile_input_test)
    # A whole plant is 23 processes: two at once on 2 cores time each other out.
    mhm_gtest(${t} LABEL faults SOURCES ${t}.cpp LIBS mhm_it_support mhm_store TIMEOUT 150
      PROPERTIES RESOURCE_LOCK mhm_whole_plant)
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    add_dependencies(${t} ${plant_binaries})
  endforeach()
  # The client whose strings are unbounded (tests/support/foreign).
  target_compile_definitions(hostile_input_test PRIVATE MHM_FOREIGN_CLIENT_BIN="$<TARGET_FILE:mhm_foreign_client>")
  add_dependencies(hostile_input_test mhm_foreign_client)
endif()
if(TARGET mhm_sim)
  mhm_gtest(overload_test LABEL faults SOURCES overload_test.cpp LIBS nlohmann_json::nlohmann_json TIMEOUT 240)
  target_compile_definitions(overload_test PRIVATE MHM_SIM_BIN="$<TARGET_FILE:mhm_sim>"
                                                   MHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(overload_test mhm_sim)
endif()
# Device refusals counted in the loaded plant: one run of each
# under `faults`, ten of each under `soak`.
if(TARGET mhm_it_support AND TARGET mhm_loadgen)
  foreach(variant faults soak)
    if(variant STREQUAL "faults")
      set(runs 1)
      set(timeout 300)
    else()
      set(runs 10)
      set(timeout 2400)
    endif()
    mhm_gtest(refusal_${variant}_test LABEL ${variant} SOURCES refusal_test.cpp LIBS mhm_it_support
      TIMEOUT ${timeout} PROPERTIES RESOURCE_LOCK mhm_whole_plant)
    target_include_directories(refusal_${variant}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(refusal_${variant}_test PRIVATE MHM_REFUSAL_RUNS=${runs}
      MHM_LOADGEN_BIN="$<TARGET_FILE:mhm_loadgen>")
    target_link_libraries(refusal_${variant}_test PRIVATE nlohmann_json::nlohmann_json)
    add_dependencies(refusal_${variant}_test ${plant_binaries} mhm_loadgen)
  endforeach()
endif()
