# Google Benchmark micro-benchmarks of the hot stages (tessera bench covers
# whole scenes): tessera_micro, run by hand, not by ctest. It reaches into
# the stages' private headers under src/, so it is built from this tree only.
find_package(benchmark REQUIRED)

add_executable(tessera_micro micro_stages.cpp micro_shaders.cpp)
# src/ for the stages' headers; this folder so that foreach_target.h finds
# micro_shaders.cpp by the name its HWY_TARGET_INCLUDE gives.
target_include_directories(tessera_micro PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_micro PRIVATE tessera benchmark::benchmark tessera_image_flags tessera_warnings)
