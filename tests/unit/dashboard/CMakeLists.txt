# The dashboard's geometry and its view of the plant, without DDS (label unit).
if(TARGET mhm_dashboard_view)
  foreach(t geometry_test plant_view_test)
    mhm_gtest(${t} LABEL unit SOURCES ${t}.cpp LIBS mhm_dashboard_view TIMEOUT 30)
    target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/dashboard/src)
  endforeach()
endif()
