# libFuzzer targets, built with clang apart from the main (g++) build:
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ && cmake --build build-fuzz
# fuzz/run.sh does that and runs each target for a bounded time.
cmake_minimum_required(VERSION 3.22)
project(mhm_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "fuzz/: libFuzzer needs clang (-DCMAKE_CXX_COMPILER=clang++)")
endif()
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)

set(MHM_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g -O1)
set(core ${CMAKE_CURRENT_SOURCE_DIR}/../manager/core)
file(GLOB MHM_FUZZ_CORE_SOURCES CONFIGURE_DEPENDS ${core}/src/*.cpp)
add_library(mhm_core_fuzz STATIC ${MHM_FUZZ_CORE_SOURCES})
target_include_directories(mhm_core_fuzz PUBLIC ${core}/include)
target_link_libraries(mhm_core_fuzz PUBLIC yaml-cpp Eigen3::Eigen)
# The core's warnings are policed by the g++ build (mhm_target); clang's own
# extra diagnostics on it would only break this build.
target_compile_options(mhm_core_fuzz PUBLIC ${MHM_FUZZ_FLAGS})
target_link_options(mhm_core_fuzz PUBLIC -fsanitize=address,undefined)

foreach(target config_fuzzer requests_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE mhm_core_fuzz)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
