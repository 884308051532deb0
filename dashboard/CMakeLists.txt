# The operator's dashboard: the view built from the plant's samples (no DDS)
# and drawn with the core's plant geometry (core::PlantGeometry), and the
# mhm_dashboard process (DDS + HTTP, cpp-httplib) serving the page of web/,
# built in.

add_library(mhm_dashboard_view STATIC src/plant_view.cpp src/token.cpp)
target_include_directories(mhm_dashboard_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                              PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mhm_dashboard_view PUBLIC mhm_core mhm_wire nlohmann_json::nlohmann_json)
mhm_target(mhm_dashboard_view)

file(GLOB web_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
set(web_cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_custom_command(
  OUTPUT ${web_cpp}
  COMMAND ${CMAKE_COMMAND} -DWEB_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web -DOUT=${web_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  DEPENDS ${web_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  COMMENT "Embedding the dashboard's page")

# Debian builds cpp-httplib as a shared library (libcpp-httplib-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(mhm_dashboard src/main.cpp ${web_cpp})
target_include_directories(mhm_dashboard PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mhm_dashboard PRIVATE mhm_dashboard_view mhm_client PkgConfig::HTTPLIB Threads::Threads)
mhm_target(mhm_dashboard)
