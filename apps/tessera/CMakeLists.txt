# The tessera command: render (built-in scene to PNG), with bench, view and
# scene loading to follow as their own subcommands.
add_library(tessera_default_scene STATIC default_scene.cpp default_shaders.cpp)
target_include_directories(tessera_default_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_default_scene PUBLIC tessera PRIVATE tessera_image_flags tessera_warnings)

add_executable(tessera_cli main.cpp bench_scenes.cpp bench_shaders.cpp)
set_target_properties(tessera_cli PROPERTIES OUTPUT_NAME tessera)
target_link_libraries(tessera_cli PRIVATE tessera_default_scene tessera tessera_present tessera_warnings)
