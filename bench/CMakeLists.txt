# Google Benchmark micro-benchmarks of the hot stages (tessera bench covers
# whole scenes): tessera_micro, run by hand, not by ctest. It reaches into
# the stages' private headers under src/, so it is built from this tree only.
find_package(benchmark REQUIRED)

# The shader is the benchmark scenes' own, from the tessera command's scenes.
if(NOT TARGET tessera_scenes)
  message(STATUS "tessera_micro needs TESSERA_BUILD_APPS (it uses the bench scenes' shader); not built")
  return()
endif()

add_executable(tessera_micro micro_stages.cpp micro_texel_order.cpp)
# src/ for the stages' headers.
target_include_directories(tessera_micro PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_micro PRIVATE tessera tessera_scenes benchmark::benchmark tessera_image_flags
  tessera_warnings)
