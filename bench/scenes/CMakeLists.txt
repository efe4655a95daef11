# The reference benchmark scenes and their shaders, built from their
# formulas so that any renderer can draw the same frames: `tessera bench`
# times them, the texture tests check the landscape against its goldens,
# tessera_micro uses their shader. The scene_* scenes render glTF models
# through the scene renderer.
add_library(tessera_bench_scenes STATIC bench_scenes.cpp bench_shaders.cpp model_scenes.cpp)
# ../reference/crate.hpp: the crate texture, shared with the OpenGL reference.
target_include_directories(tessera_bench_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../reference)
target_link_libraries(tessera_bench_scenes PUBLIC tessera PRIVATE tessera_scene_render tessera_image_flags tessera_warnings)
# The scene_* models, read when a scene is prepared (never by the tests).
target_compile_definitions(tessera_bench_scenes PRIVATE
  TESSERA_BENCH_MODELS_DIR="${PROJECT_SOURCE_DIR}/tests/assets/gltf")
