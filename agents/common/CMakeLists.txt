# The device seam (device.hpp) and fault injection around any device: no DDS,
# so the simulator (sim/devices) builds on it too.
add_library(mhm_device STATIC src/faulty_device.cpp)
target_include_directories(mhm_device PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mhm_device PUBLIC mhm_core)
mhm_target(mhm_device)
