# The tessera command: render (built-in scene to PNG), with bench, view and
# scene loading to follow as their own subcommands.
# The built-in scene and the benchmark scenes with their shaders; the
# determinism test and the micro-benchmarks use them too.
add_library(tessera_scenes STATIC default_scene.cpp default_shaders.cpp bench_scenes.cpp bench_shaders.cpp)
# bench/reference/crate.hpp: SCENES.md's crate, shared with the OpenGL reference.
target_include_directories(tessera_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${PROJECT_SOURCE_DIR}/bench/reference)
target_link_libraries(tessera_scenes PUBLIC tessera PRIVATE tessera_image_flags tessera_warnings)

add_executable(tessera_cli main.cpp scene_commands.cpp scene_setup.cpp)
set_target_properties(tessera_cli PROPERTIES OUTPUT_NAME tessera)
target_link_libraries(tessera_cli PRIVATE tessera_scenes tessera_scene_render tessera_scene tessera tessera_present tessera_warnings)
