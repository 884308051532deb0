# mhm_core: the manager as pure C++. No Fast DDS, no threads, no clock reads
# (tests/unit/config/purity_test.cpp enforces it).
file(GLOB MHM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(mhm_core STATIC ${MHM_CORE_SOURCES})
target_include_directories(mhm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mhm_core PUBLIC yaml-cpp Eigen3::Eigen)
mhm_target(mhm_core)
