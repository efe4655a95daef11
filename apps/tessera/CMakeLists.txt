# The tessera command: render, view, bench and info; it draws the classic
# scene of demos/ and the benchmark scenes of bench/scenes.

# CLI11 (Debian's libcli11-dev), header only, parses the command line.
find_package(CLI11 CONFIG REQUIRED)
add_executable(tessera_cli main.cpp cli_options.cpp scene_setup.cpp render_command.cpp classic_command.cpp
  bench_command.cpp info_command.cpp)
set_target_properties(tessera_cli PROPERTIES OUTPUT_NAME tessera)
target_link_libraries(tessera_cli PRIVATE tessera_viewer tessera_demos tessera_bench_scenes tessera_scene_render tessera_scene tessera tessera_present
  CLI11::CLI11 tessera_warnings)
if(TESSERA_BUILD_VIEWER)
  target_sources(tessera_cli PRIVATE view_command.cpp)
  target_link_libraries(tessera_cli PRIVATE tessera_window)
  target_compile_definitions(tessera_cli PRIVATE TESSERA_HAS_VIEWER=1)
endif()
