# The plant under docker-compose (label compose; skipped without a Docker engine).
add_test(NAME compose_plant
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(compose_plant PROPERTIES LABELS compose TIMEOUT 300 SKIP_RETURN_CODE 77)
