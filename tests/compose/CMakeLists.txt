# The plant under docker-compose (label compose; skipped without a Docker engine).
add_test(NAME compose_plant
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# A whole plant of its own (24 containers): not beside another on 2 cores.
set_tests_properties(compose_plant PROPERTIES LABELS compose TIMEOUT 300 SKIP_RETURN_CODE 77
  RESOURCE_LOCK mhm_whole_plant)
