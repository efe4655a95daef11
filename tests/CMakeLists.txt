# The test suite: GoogleTest binaries labelled unit, property, golden and
# badinput, so CI can run subsets (the sanitizer build runs unit and badinput).
find_package(GTest REQUIRED)

add_library(tessera_test_support STATIC
  support/image_compare.cpp support/reference_raster.cpp support/test_shaders.cpp support/test_shaders_samples_targets.cpp
  support/render_helpers.cpp support/reference_sampler.cpp support/sampler_properties.cpp)
target_include_directories(tessera_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tessera_test_support PUBLIC tessera tessera_present GTest::gtest
  tessera_image_flags PRIVATE tessera_warnings)
target_compile_definitions(tessera_test_support PUBLIC
  TESSERA_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  TESSERA_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")

# The sanitizer build runs only the unit and badinput labels (CMakePresets'
# asan test preset), so there a suite with neither is not built at all.
function(tessera_test name label)
  if(TESSERA_SANITIZE AND NOT "${label}" MATCHES "unit|badinput")
    return()
  endif()
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE tessera_test_support GTest::gtest_main tessera_warnings)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${label}" TIMEOUT 600)
endfunction()

tessera_test(assembler_test unit assembler_test.cpp)
tessera_test(clip_test unit clip_test.cpp)
tessera_test(image_test "unit;badinput" image_test.cpp)
# Makes its JPEG inputs with libjpeg's compressor rather than keeping binaries.
tessera_test(image_load_test "unit;badinput" image_load_test.cpp)
target_link_libraries(image_load_test PRIVATE PkgConfig::JPEG)
# The one reader of input files, FIFOs and files that change while read.
tessera_test(whole_file_test "unit;badinput" whole_file_test.cpp)
tessera_test(text_test unit text_test.cpp)
tessera_test(reference_raster_test unit reference_raster_test.cpp)
tessera_test(reference_sampler_test "unit;property" reference_sampler_test.cpp)
tessera_test(sampler_test "unit;property" sampler_test.cpp)
tessera_test(raster_test unit raster_tiles_test.cpp raster_rules_test.cpp)
tessera_test(tile_buffer_test unit tile_buffer_test.cpp)
tessera_test(watertight_test property watertight_test.cpp)
tessera_test(edge_arithmetic_test property edge_arithmetic_test.cpp)
tessera_test(golden_test golden golden_test.cpp)
tessera_test(stencil_golden_test golden stencil_golden_test.cpp)
tessera_test(draw_test unit draw_vertex_fetch_test.cpp draw_pass_test.cpp)
tessera_test(bad_input_test badinput bad_primitives_test.cpp bad_calls_test.cpp)
tessera_test(clip_render_test unit clip_render_test.cpp)
tessera_test(depth_test unit depth_test.cpp)
tessera_test(interpolation_test unit interpolation_test.cpp)
tessera_test(determinism_test property determinism_test.cpp)
tessera_test(shader_test unit shader_test.cpp)
tessera_test(fragment_ops_test "unit;badinput" fragment_ops_test.cpp)
tessera_test(depth_bias_test unit depth_bias_test.cpp)
tessera_test(stencil_test "unit;badinput" stencil_test.cpp)
tessera_test(fog_test unit fog_test.cpp)
tessera_test(accum_test "unit;badinput" accum_test.cpp)
tessera_test(clear_test unit clear_test.cpp)
tessera_test(depth_clamp_test unit depth_clamp_test.cpp)
tessera_test(msaa_test unit msaa_test.cpp)
tessera_test(resolve_test "unit;property" resolve_test.cpp)
tessera_test(formats_test "unit;badinput" formats_storage_test.cpp formats_colour_test.cpp formats_depth_test.cpp)
# The output transform pass (src/post): against double-precision curves,
# every source and target format, bad arguments, threads and SIMD targets.
tessera_test(tone_map_test unit tone_map_test.cpp)
target_link_libraries(tone_map_test PRIVATE tessera_post)
tessera_test(tile_output_test "unit;property" tile_output_test.cpp)
target_link_libraries(tile_output_test PRIVATE tessera_post)
# The glTF metallic-roughness BRDF and Blinn-Phong (brdf.hpp) against
# double-precision references, white-furnace integrals and edge inputs.
tessera_test(brdf_test unit brdf_test.cpp)
# The determinism test renders the classic scene (demos/) too.
if(TARGET determinism_test)
  target_link_libraries(determinism_test PRIVATE tessera_demos)
endif()
# The landscape_* scenes at 320 x 180 against goldens and a supersampled
# ground truth, with the benchmark's camera and shader and its crate texture
# (bench/reference/crate.hpp). Labelled golden only: its 2560 x 1440 ground
# truth is too slow for the sanitizer job, which runs unit and badinput.
# And textures through the device: draws with the same TexturedColor
# shader, and mip chains checked against crate.hpp's.
tessera_test(texture_golden_test golden texture_golden_test.cpp)
tessera_test(texture_test "unit;badinput" texture_validation_test.cpp texture_contents_test.cpp
             texture_sampling_test.cpp)
foreach(t texture_golden_test texture_test)
  if(NOT TARGET ${t})
    continue()
  endif()
  target_link_libraries(${t} PRIVATE tessera_bench_scenes)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/bench/reference)
endforeach()

# Scenes from files (src/scene): the glTF and OBJ loaders on the sample
# models copied into tests/assets (with their attribution), their errors on
# broken files the tests write themselves, and animation sampling and
# posing against double-precision references.
function(tessera_scene_test name label)
  tessera_test(${name} "${label}" ${ARGN})
  if(NOT TARGET ${name})
    return()
  endif()
  target_link_libraries(${name} PRIVATE tessera_scene)
  target_compile_definitions(${name} PRIVATE TESSERA_TEST_ASSETS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/assets")
endfunction()
tessera_scene_test(gltf_load_test unit gltf_samples_test.cpp gltf_accessors_test.cpp gltf_materials_scenes_test.cpp
                   gltf_tangents_test.cpp)
tessera_scene_test(scene_bad_input_test badinput scene_bad_input_test.cpp)
tessera_scene_test(animation_test unit animation_sampling_test.cpp animation_pose_test.cpp)
tessera_scene_test(obj_load_test "unit;badinput" obj_load_test.cpp)
# Environment lighting: .hdr and .exr files the test writes itself, the
# octahedral map, the sky, and the prefiltered maps against double-precision
# integrals. Writes its EXR inputs with tinyexr.
tessera_scene_test(environment_test "unit;badinput" environment_decode_test.cpp environment_maps_test.cpp)
if(TARGET environment_test)
  find_package(tinyexr REQUIRED)
  target_link_libraries(environment_test PRIVATE tinyexr::tinyexr)
endif()
# The sample models rendered (tests/golden/scenes), skinning and morphing
# against double-precision references. Golden only: it decodes the large
# models' textures, too slow for the unoptimised sanitizer build.
tessera_scene_test(scene_render_test golden scene_render_test.cpp)
if(TARGET scene_render_test)
  target_link_libraries(scene_render_test PRIVATE tessera_scene_render)
endif()
# What the scene renderer draws behind a scene: the built-in sky against
# its analytic model, and a named background colour as the output pixel.
tessera_scene_test(scene_background_test golden scene_background_test.cpp)
if(TARGET scene_background_test)
  target_link_libraries(scene_background_test PRIVATE tessera_scene_render)
endif()
# The shading models rendered: Lambert, Blinn-Phong, Gouraud and flat
# against double-precision references, a white furnace, normal and light
# maps, shadows, and shaded goldens (tests/golden/shading) on 1 and 3
# threads. Golden only, as scene_render_test: it decodes the large models.
tessera_scene_test(shading_test golden shading_ladder_test.cpp shading_maps_test.cpp shading_lights_test.cpp
                   shading_golden_test.cpp)
if(TARGET shading_test)
  target_link_libraries(shading_test PRIVATE tessera_scene_render)
endif()

# The viewer's keys and mouse without a window (src/viewer/
# viewer_controls.hpp): the orbit camera against SceneRenderer's framing,
# the live settings, the render line a screenshot prints, the overlay.
if(TARGET tessera_viewer)
  tessera_test(viewer_controls_test unit viewer_controls_test.cpp)
  if(TARGET viewer_controls_test)
    target_link_libraries(viewer_controls_test PRIVATE tessera_viewer)
  endif()
endif()

# The installed package used from another project (tests/consumer).
add_test(NAME consumer_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer_work)
set_tests_properties(consumer_test PROPERTIES LABELS consumer TIMEOUT 900)
# The README quotes the example the consumer test builds, word for word.
add_test(NAME readme_example COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_example_check.sh
  ${PROJECT_SOURCE_DIR}/README.md ${CMAKE_CURRENT_SOURCE_DIR}/consumer/example.cpp)
set_tests_properties(readme_example PROPERTIES LABELS unit)
tessera_test(setup_test unit setup_test.cpp)

# The command line: a render succeeds and writes its PNG; bad options and
# values fail with one line.
if(TARGET tessera_cli)
  add_test(NAME cli_render COMMAND tessera_cli render --size 64x36 --threads 2 -o ${CMAKE_CURRENT_BINARY_DIR}/cli_render.png)
  add_test(NAME cli_render_16bit COMMAND tessera_cli render --classic --size 64x36 --threads 2 --format rgba16f
           -o ${CMAKE_CURRENT_BINARY_DIR}/cli_render16.png)
  add_test(NAME cli_bad_format COMMAND tessera_cli render --classic --format rgb9)
  add_test(NAME cli_bad_option COMMAND tessera_cli render --no-such-option)
  add_test(NAME cli_bad_size COMMAND tessera_cli render --size 0x10)
  add_test(NAME cli_bad_threads COMMAND tessera_cli render --threads many)
  add_test(NAME cli_unknown_scene COMMAND tessera_cli bench --scene nope)
  # Each must print its one clear line (a crash would not).
  set_tests_properties(cli_bad_option PROPERTIES PASS_REGULAR_EXPRESSION "tessera: unknown option '--no-such-option'")
  set_tests_properties(cli_bad_size PROPERTIES PASS_REGULAR_EXPRESSION "tessera: --size takes WxH")
  set_tests_properties(cli_bad_threads PROPERTIES PASS_REGULAR_EXPRESSION "tessera: --threads takes a whole number")
  set_tests_properties(cli_unknown_scene PROPERTIES PASS_REGULAR_EXPRESSION "tessera: unknown scene 'nope'; the scenes are: fill_flat")
  set_tests_properties(cli_render_16bit PROPERTIES PASS_REGULAR_EXPRESSION "16-bit PNG")
  set_tests_properties(cli_bad_format PROPERTIES PASS_REGULAR_EXPRESSION "tessera: --format takes rgba8, bgra8")
  set_tests_properties(cli_render cli_render_16bit cli_bad_option cli_bad_size cli_bad_threads cli_unknown_scene
                       cli_bad_format PROPERTIES LABELS "unit;badinput")

  # Scene files: a still, a sequence, info, and the errors of a missing or
  # broken file and of impossible options, each a non-zero exit with its
  # line (cli_expect_fail.sh checks both).
  set(assets ${CMAKE_CURRENT_SOURCE_DIR}/assets/gltf)
  set(fails bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect_fail.sh)
  add_test(NAME cli_render_gltf COMMAND tessera_cli render ${assets}/Duck/glTF-Binary/Duck.glb --size 96x64
           --threads 2 -o ${CMAKE_CURRENT_BINARY_DIR}/cli_duck.png)
  set_tests_properties(cli_render_gltf PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*cli_duck.png \\(96x64, 4212 triangles")
  add_test(NAME cli_render_sequence COMMAND tessera_cli render ${assets}/AnimatedCube/glTF/AnimatedCube.gltf
           --size 48x32 --frames 0-3 --fps 2 -o "${CMAKE_CURRENT_BINARY_DIR}/cli_cube_##.png")
  set_tests_properties(cli_render_sequence PROPERTIES PASS_REGULAR_EXPRESSION "wrote 4 frames, .*cli_cube_00.png to .*cli_cube_03.png")
  add_test(NAME cli_info_gltf COMMAND tessera_cli info ${assets}/CesiumMan/glTF-Binary/CesiumMan.glb)
  set_tests_properties(cli_info_gltf PROPERTIES PASS_REGULAR_EXPRESSION "skin 0 '[^']*': 19 joints")
  add_test(NAME cli_render_missing_file COMMAND ${fails} "^tessera: .*no_such_model.glb" $<TARGET_FILE:tessera_cli> render
           ${CMAKE_CURRENT_BINARY_DIR}/no_such_model.glb)
  # A named pipe as the scene: one line naming it and exit status 2, at
  # once (timeout turns a wait on the pipe into status 124).
  add_test(NAME cli_render_fifo COMMAND bash -c
           "rm -f '${CMAKE_CURRENT_BINARY_DIR}/cli_pipe.obj' && mkfifo '${CMAKE_CURRENT_BINARY_DIR}/cli_pipe.obj' && \
            timeout 10 '$<TARGET_FILE:tessera_cli>' render '${CMAKE_CURRENT_BINARY_DIR}/cli_pipe.obj' \
              -o '${CMAKE_CURRENT_BINARY_DIR}/cli_pipe.png' 2>'${CMAKE_CURRENT_BINARY_DIR}/cli_pipe.err'; \
            status=$?; cat '${CMAKE_CURRENT_BINARY_DIR}/cli_pipe.err'; \
            [ $status -eq 2 ] && [ $(wc -l < '${CMAKE_CURRENT_BINARY_DIR}/cli_pipe.err') -eq 1 ] && \
            grep -q \"^tessera: cannot read '.*cli_pipe.obj': not a regular file (a FIFO)$\" \
              '${CMAKE_CURRENT_BINARY_DIR}/cli_pipe.err'")
  add_test(NAME cli_render_not_a_scene COMMAND ${fails} "^tessera: .*CMakeLists.txt" $<TARGET_FILE:tessera_cli> render
           ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
  add_test(NAME cli_info_missing_file COMMAND ${fails} "^tessera: .*missing.gltf" $<TARGET_FILE:tessera_cli> info
           ${CMAKE_CURRENT_BINARY_DIR}/missing.gltf)
  add_test(NAME cli_render_bad_camera COMMAND ${fails} "camera 7 asked for, but the file has 2" $<TARGET_FILE:tessera_cli> render
           ${assets}/Cameras/glTF/Cameras.gltf --camera 7 -o ${CMAKE_CURRENT_BINARY_DIR}/cli_cam.png)
  add_test(NAME cli_render_bad_orbit COMMAND ${fails} "--orbit takes YAW,PITCH" $<TARGET_FILE:tessera_cli> render
           ${assets}/Box/glTF/Box.gltf --orbit 10)
  add_test(NAME cli_render_bad_frames COMMAND ${fails} "--frames takes A-B" $<TARGET_FILE:tessera_cli> render
           ${assets}/Box/glTF/Box.gltf --frames 5-2)
  # The shading ladder: every rung renders a file; a bad rung, a missing
  # environment file or one that is not an image fails with its line.
  foreach(rung flat gouraud phong pbr)
    add_test(NAME cli_render_shading_${rung} COMMAND tessera_cli render ${assets}/Duck/glTF-Binary/Duck.glb
             --size 64x48 --threads 2 --shading ${rung} -o ${CMAKE_CURRENT_BINARY_DIR}/cli_duck_${rung}.png)
    set_tests_properties(cli_render_shading_${rung} PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*cli_duck_${rung}.png")
  endforeach()
  add_test(NAME cli_render_bad_shading COMMAND ${fails} "--shading takes flat, gouraud, phong, pbr" $<TARGET_FILE:tessera_cli>
           render ${assets}/Box/glTF/Box.gltf --shading toon)
  add_test(NAME cli_render_missing_env COMMAND ${fails} "^tessera: .*no_such_sky.hdr" $<TARGET_FILE:tessera_cli> render
           ${assets}/Box/glTF/Box.gltf --env ${CMAKE_CURRENT_BINARY_DIR}/no_such_sky.hdr)
  add_test(NAME cli_render_env_not_hdr COMMAND ${fails} "^tessera: .*CMakeLists.txt" $<TARGET_FILE:tessera_cli> render
           ${assets}/Box/glTF/Box.gltf --env ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
  add_test(NAME cli_render_bad_exposure COMMAND ${fails} "--exposure takes stops" $<TARGET_FILE:tessera_cli> render
           --exposure nan)
  # A .glb cut short, as a user's interrupted download would be: the
  # command names it and the problem, and exits non-zero.
  add_test(NAME cli_render_truncated_glb COMMAND bash -c
           "head -c 700 '${assets}/Box/glTF-Binary/Box.glb' > '${CMAKE_CURRENT_BINARY_DIR}/cli_cut.glb' && \
            bash '${CMAKE_CURRENT_SOURCE_DIR}/cli_expect_fail.sh' 'cli_cut.glb: .*(length|truncat|bytes)' \
            '$<TARGET_FILE:tessera_cli>' render '${CMAKE_CURRENT_BINARY_DIR}/cli_cut.glb'")
  set_tests_properties(cli_render_gltf cli_render_sequence cli_info_gltf cli_render_missing_file cli_render_truncated_glb
                       cli_render_fifo
                       cli_render_not_a_scene cli_info_missing_file cli_render_bad_camera cli_render_bad_orbit
                       cli_render_bad_frames cli_render_shading_flat cli_render_shading_gouraud
                       cli_render_shading_phong cli_render_shading_pbr cli_render_bad_shading
                       cli_render_missing_env cli_render_env_not_hdr cli_render_bad_exposure
                       PROPERTIES LABELS "unit;badinput")
endif()

# The parser (CLI11): each command's generated help, a value missing at
# the end, an argument or option a command does not take, a command that
# does not exist, and a scene file after its options.
if(TARGET tessera_cli)
  add_test(NAME cli_help COMMAND tessera_cli --help)
  set_tests_properties(cli_help PROPERTIES PASS_REGULAR_EXPRESSION "render .*view .*bench .*info")
  add_test(NAME cli_render_help COMMAND tessera_cli render --help)
  set_tests_properties(cli_render_help PROPERTIES PASS_REGULAR_EXPRESSION "Render options:.*--orbit YAW,PITCH")
  add_test(NAME cli_classic_help COMMAND tessera_cli render --classic --help)
  set_tests_properties(cli_classic_help PROPERTIES PASS_REGULAR_EXPRESSION "--format FORMAT.*--tile N")
  add_test(NAME cli_bench_list COMMAND tessera_cli bench --list)
  set_tests_properties(cli_bench_list PROPERTIES PASS_REGULAR_EXPRESSION "fill_flat +available")
  add_test(NAME cli_bench_json COMMAND tessera_cli bench --json --scene fill_flat --frames 1 --min-seconds 0 --threads 2)
  set_tests_properties(cli_bench_json PROPERTIES PASS_REGULAR_EXPRESSION
                       "^\\{\"threads\": 2, \"scenes\": \\[\n  \\{\"scene\": \"fill_flat\", \"available\": true, \"ms_per_frame\": [0-9.]+, \"rate\": [0-9.]+, \"unit\": \"Mpixels/s\", \"frames\": [0-9]+\\}\n\\]\\}")
  add_test(NAME cli_bench_json_csv COMMAND ${fails} "^tessera: --csv excludes --json" $<TARGET_FILE:tessera_cli>
           bench --json --csv)
  add_test(NAME cli_no_command COMMAND ${fails} "^Usage: tessera" $<TARGET_FILE:tessera_cli>)
  add_test(NAME cli_unknown_command COMMAND ${fails} "^tessera: unknown command 'paint'" $<TARGET_FILE:tessera_cli> paint)
  add_test(NAME cli_missing_value COMMAND ${fails} "^tessera: option --size needs a value$" $<TARGET_FILE:tessera_cli>
           render --size)
  add_test(NAME cli_extra_file COMMAND ${fails} "^tessera: unexpected argument 'b.glb' for render" $<TARGET_FILE:tessera_cli>
           render a.glb b.glb)
  add_test(NAME cli_classic_scene_option COMMAND ${fails} "^tessera: unknown option '--camera' for render"
           $<TARGET_FILE:tessera_cli> render --classic --camera 1)
  add_test(NAME cli_info_two_files COMMAND ${fails} "^tessera: unexpected argument 'b.glb' for info"
           $<TARGET_FILE:tessera_cli> info a.glb b.glb)
  add_test(NAME cli_render_file_last COMMAND tessera_cli render --size 48x32 --threads 2 -o ${CMAKE_CURRENT_BINARY_DIR}/cli_box_last.png
           ${assets}/Box/glTF-Binary/Box.glb)
  set_tests_properties(cli_render_file_last PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*cli_box_last.png \\(48x32, 12 triangles")
  set_tests_properties(cli_help cli_render_help cli_classic_help cli_bench_list cli_bench_json cli_bench_json_csv cli_no_command cli_unknown_command
                       cli_missing_value cli_extra_file cli_classic_scene_option cli_info_two_files cli_render_file_last
                       PROPERTIES LABELS "unit;badinput")
endif()

# x11_drive (support/x11_*.cpp): finds a window under Xvfb by title, sends
# it keys, drags and wheel clicks through XTEST, captures it to a PNG and
# closes it, for the tests of `tessera view`. Built only where Xlib and the
# XTEST client library are; its self-test (label window) skips with 77 when
# xvfb-run or xauth is missing.
find_package(X11)
if(X11_FOUND AND X11_XTest_FOUND)
  add_executable(x11_drive support/x11_drive.cpp support/x11_windows.cpp support/x11_input.cpp
                           support/x11_capture.cpp support/x11_selftest.cpp)
  target_link_libraries(x11_drive PRIVATE X11::X11 X11::Xtst tessera_present tessera_warnings)
  add_test(NAME x11_drive_selftest
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/x11_drive_selftest.sh $<TARGET_FILE:x11_drive>
                   ${CMAKE_CURRENT_BINARY_DIR}/x11_drive_work)
  set_tests_properties(x11_drive_selftest PROPERTIES LABELS window RUN_SERIAL TRUE TIMEOUT 60
                       SKIP_RETURN_CODE 77)
endif()

# --wireframe, --affine and --target on the command line (the viewer's
# screenshots print them), and a bad --target.
if(TARGET tessera_cli)
  add_test(NAME cli_render_wireframe_affine COMMAND tessera_cli render ${assets}/BoxTextured/glTF-Binary/BoxTextured.glb
           --size 64x48 --threads 2 --wireframe --affine --orbit 30,20 --target 0.1,0,0
           -o ${CMAKE_CURRENT_BINARY_DIR}/cli_box_wire.png)
  set_tests_properties(cli_render_wireframe_affine PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*cli_box_wire.png")
  add_test(NAME cli_render_bad_target COMMAND ${fails} "--target takes X,Y,Z" $<TARGET_FILE:tessera_cli> render
           ${assets}/Box/glTF/Box.gltf --target 1,2)
  set_tests_properties(cli_render_wireframe_affine cli_render_bad_target PROPERTIES LABELS "unit;badinput")
endif()

# The viewer (apps/tessera/view_command.cpp). Without a display it says so
# in one line and exits non-zero; its options fail as render's do. In a
# window under Xvfb (viewer_window_test.sh, label window, serial: one X
# server at a time): keys, a drag and the wheel move the camera and switch
# settings, screenshots equal `tessera render` with the line they print,
# and the captured window shows that picture. png_diff compares PNGs there.
if(TARGET tessera_cli AND TESSERA_BUILD_VIEWER)
  add_test(NAME cli_view_no_display COMMAND env -u DISPLAY -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER
           bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect_fail.sh "^tessera: no display to open a window on"
           $<TARGET_FILE:tessera_cli> view ${assets}/Box/glTF-Binary/Box.glb --size 64x48)
  add_test(NAME cli_view_bad_option COMMAND ${fails} "unknown option '--nope' for view" $<TARGET_FILE:tessera_cli>
           view --nope)
  add_test(NAME cli_view_missing_file COMMAND ${fails} "^tessera: .*no_such_model.glb" $<TARGET_FILE:tessera_cli>
           view ${CMAKE_CURRENT_BINARY_DIR}/no_such_model.glb)
  add_test(NAME cli_view_bad_size COMMAND ${fails} "--size takes WxH" $<TARGET_FILE:tessera_cli> view --size 0x5)
  set_tests_properties(cli_view_no_display cli_view_bad_option cli_view_missing_file cli_view_bad_size
                       PROPERTIES LABELS "unit;badinput")
  if(TARGET x11_drive)
    add_executable(png_diff support/png_diff.cpp)
    target_link_libraries(png_diff PRIVATE tessera_present tessera_warnings)
    add_test(NAME viewer_window_test
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_window_test.sh $<TARGET_FILE:tessera_cli>
                     $<TARGET_FILE:x11_drive> $<TARGET_FILE:png_diff> ${CMAKE_CURRENT_BINARY_DIR}/viewer_window_work
                     ${assets})
    set_tests_properties(viewer_window_test PROPERTIES LABELS window RUN_SERIAL TRUE TIMEOUT 300
                         SKIP_RETURN_CODE 77)
  endif()
endif()
