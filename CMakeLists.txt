# Tessera: a complete 3D graphics pipeline on the CPU.
cmake_minimum_required(VERSION 3.22)
project(tessera VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TESSERA_BUILD_TESTS "Build the test suite" ON)
option(TESSERA_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(TESSERA_BUILD_APPS "Build the tessera command" ON)
option(TESSERA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TESSERA_REDUCED_TARGETS "Compile only the baseline SIMD target (faster sanitizer builds)" OFF)
option(TESSERA_BUILD_VIEWER "Build the window library and `tessera view` (needs SDL2)" ON)

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)
pkg_check_modules(JPEG REQUIRED IMPORTED_TARGET libjpeg)

# Image maths must give the same bits on every CPU and SIMD target: no
# contraction into FMA (only some targets have it), no fast-math.
include(cmake/TesseraFlags.cmake)

add_subdirectory(src)
# The demonstration and benchmark scenes: libraries of their own, which the
# command, the tests and the micro-benchmarks link.
if(TESSERA_BUILD_APPS OR TESSERA_BUILD_TESTS OR TESSERA_BUILD_BENCH)
  add_subdirectory(demos)
  add_subdirectory(bench)
endif()
if(TESSERA_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(TESSERA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/TesseraInstall.cmake)
