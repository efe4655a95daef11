# The tessera command: render, view, bench and info; it draws the classic
# scene of demos/ and the benchmark scenes of bench/scenes.

# What the viewer's input does and its overlay, apart from any window, so
# that the tests drive them with events of their own.
add_library(tessera_viewer_controls STATIC viewer_controls.cpp viewer_overlay.cpp)
target_include_directories(tessera_viewer_controls PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessera_viewer_controls PUBLIC tessera_scene_render tessera_present
  PRIVATE tessera_warnings)

# CLI11 (Debian's libcli11-dev), header only, parses the command line.
find_package(CLI11 CONFIG REQUIRED)
add_executable(tessera_cli main.cpp cli_options.cpp scene_setup.cpp render_command.cpp classic_command.cpp
  bench_command.cpp info_command.cpp)
set_target_properties(tessera_cli PROPERTIES OUTPUT_NAME tessera)
target_link_libraries(tessera_cli PRIVATE tessera_demos tessera_bench_scenes tessera_scene_render tessera_scene tessera tessera_present CLI11::CLI11
  tessera_warnings)
if(TESSERA_BUILD_VIEWER)
  target_sources(tessera_cli PRIVATE view_command.cpp)
  target_link_libraries(tessera_cli PRIVATE tessera_viewer_controls tessera_window)
  target_compile_definitions(tessera_cli PRIVATE TESSERA_HAS_VIEWER=1)
endif()
