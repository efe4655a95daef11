# The benchmark scenes (scenes/, a library the command and the tests use,
# built whatever TESSERA_BUILD_BENCH says), and with TESSERA_BUILD_BENCH the
# Google Benchmark micro-benchmarks of the hot stages (tessera bench covers
# whole scenes): tessera_micro, run by hand, not by ctest. It reaches into
# the stages' private headers under src/, so it is built from this tree only.
add_subdirectory(scenes)
if(NOT TESSERA_BUILD_BENCH)
  return()
endif()
find_package(benchmark REQUIRED)

add_executable(tessera_micro micro_stages.cpp micro_texel_order.cpp)
# src/ for the stages' headers.
target_include_directories(tessera_micro PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_micro PRIVATE tessera tessera_bench_scenes benchmark::benchmark tessera_image_flags
  tessera_warnings)
