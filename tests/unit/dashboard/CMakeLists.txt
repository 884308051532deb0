# The dashboard's view of the plant, without DDS (label unit); the geometry
# it draws is the core's (tests/unit/core/plant_geometry_test.cpp).
if(TARGET mhm_dashboard_view)
  mhm_gtest(plant_view_test LABEL unit SOURCES plant_view_test.cpp LIBS mhm_dashboard_view TIMEOUT 30)
  target_include_directories(plant_view_test PRIVATE ${PROJECT_SOURCE_DIR}/dashboard/src)
endif()
