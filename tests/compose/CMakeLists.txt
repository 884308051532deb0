# The plant under docker-compose (label compose; skipped without a Docker engine).
add_test(NAME compose_plant
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# A whole plant of its own (24 containers): not beside another on 2 cores.
set_tests_properties(compose_plant PROPERTIES LABELS compose TIMEOUT 600 SKIP_RETURN_CODE 77
  RESOURCE_LOCK mhm_whole_plant)

# The checked-in docker-compose.yml is what `mhm_launch --compose` makes of
# the default plant (label unit: no Docker needed).
if(TARGET mhm_launch)
  add_test(NAME compose_file_is_generated
    COMMAND bash -c "cd '${PROJECT_SOURCE_DIR}' && '$<TARGET_FILE:mhm_launch>' --compose launch/plant.yaml | diff -u docker-compose.yml - && echo 'docker-compose.yml is mhm_launch --compose launch/plant.yaml'")
  set_tests_properties(compose_file_is_generated PROPERTIES LABELS unit TIMEOUT 30)
endif()
