# The reference benchmark scenes and their shaders, built from their
# formulas so that any renderer can draw the same frames: `tessera bench`
# times them, the texture tests check the landscape against its goldens,
# tessera_micro uses their shader.
add_library(tessera_bench_scenes STATIC bench_scenes.cpp bench_shaders.cpp)
# ../reference/crate.hpp: the crate texture, shared with the OpenGL reference.
target_include_directories(tessera_bench_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference)
target_link_libraries(tessera_bench_scenes PUBLIC tessera PRIVATE tessera_image_flags tessera_warnings)
