cmake_minimum_required(VERSION 3.22)
project(mhm VERSION 0.1.0 LANGUAGES CXX)

# mhm: the Motion and Housekeeping Manager of a robotic CD library.
# The folders are the architecture: manager/core is pure C++ (no middleware,
# no threads, no clock); sim/ runs it in virtual time; idl/, agents/ and
# manager/dds put it on Fast DDS.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every program in one folder, so the launcher, scripts and images find the
# plant's processes side by side (build/bin/mhm_manager, build/bin/mhm_player...).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(MHM_WITH_DDS "Build the Fast DDS processes (agents, manager, clients)" ON)
option(MHM_WITH_BENCH "Build the Google Benchmark targets" ON)
option(MHM_WITH_TESTS "Build the tests" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(MhmWarnings)

find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

enable_testing()

add_subdirectory(manager/core)
find_package(SQLite3 REQUIRED)
add_subdirectory(manager/store)
add_subdirectory(agents/common)  # the device seam, which the simulator implements
add_subdirectory(sim)
if(MHM_WITH_DDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
  find_package(SQLite3 REQUIRED)
  include(FastDdsGen)
  add_subdirectory(idl)
  add_subdirectory(agents)
  add_subdirectory(manager/dds)
  add_subdirectory(launch)
  add_subdirectory(dashboard)
endif()
if(MHM_WITH_TESTS)
  add_subdirectory(tests)
endif()
if(MHM_WITH_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
