# The dashboard's geometry and its view of the plant, without DDS (label unit).
if(TARGET mhm_dashboard_view)
  mhm_gtest(mhm_dashboard_test LABEL unit SOURCES geometry_test.cpp plant_view_test.cpp
    LIBS mhm_dashboard_view TIMEOUT 30)
  target_include_directories(mhm_dashboard_test PRIVATE ${PROJECT_SOURCE_DIR}/dashboard/src)
endif()
