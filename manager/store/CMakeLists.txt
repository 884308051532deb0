# mhm_store: the manager's SQLite store (DESIGN.md section 3).
# Pure C++ over the core and SQLite: no DDS, so the unit tests and the
# simulator can use it as well as mhm_manager.
add_library(mhm_store STATIC src/sqlite.cpp src/store.cpp src/store_load.cpp src/store_outputs.cpp)
target_include_directories(mhm_store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mhm_store PUBLIC mhm_core PRIVATE SQLite::SQLite3)
mhm_target(mhm_store)
