# The wire types, their conversions, QoS, the contract written beside the IDL
# and the command-line helpers (label unit).
foreach(t convert_test qos_test cli_test agent_status_test contract_test link_watch_test auth_watch_test)
  mhm_gtest(${t} LABEL unit SOURCES ${t}.cpp LIBS mhm_wire)
  target_compile_definitions(${t} PRIVATE MHM_PLANT_YAML="${PROJECT_SOURCE_DIR}/launch/plant.yaml"
                                          MHM_WIRE_MD="${PROJECT_SOURCE_DIR}/idl/WIRE.md")
endforeach()
