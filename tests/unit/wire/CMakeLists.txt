mhm_gtest(mhm_wire_test LABEL unit
  SOURCES convert_test.cpp qos_test.cpp cli_test.cpp agent_status_test.cpp contract_test.cpp
  LIBS mhm_wire)
target_compile_definitions(mhm_wire_test PRIVATE MHM_PLANT_YAML="${PROJECT_SOURCE_DIR}/launch/plant.yaml")
target_compile_definitions(mhm_wire_test PRIVATE MHM_WIRE_MD="${PROJECT_SOURCE_DIR}/idl/WIRE.md")
