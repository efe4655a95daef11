# The pipeline library, one object library per stage (docs/architecture.md), and
# the present library (PNG and JPEG files) on top of it.

function(tessera_stage name)
  add_library(tessera_${name} OBJECT ${ARGN})
  target_include_directories(tessera_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_link_libraries(tessera_${name} PUBLIC PkgConfig::HWY Threads::Threads
    tessera_image_flags PRIVATE tessera_warnings)
endfunction()

tessera_stage(core core/math.cpp core/errors.cpp core/thread_pool.cpp core/simd_targets.cpp)
tessera_stage(vertex vertex/vertex_fetch.cpp)
tessera_stage(assemble assemble/assembler.cpp)
tessera_stage(clip clip/clipper.cpp clip/outcode_simd.cpp)
tessera_stage(setup setup/triangle_setup.cpp setup/setup_simd.cpp)
tessera_stage(bin bin/binner.cpp)
tessera_stage(raster raster/rasterizer.cpp)
tessera_stage(output output/tile_buffer.cpp output/tile_store_simd.cpp output/tile_output_simd.cpp output/tone_curve.cpp
              output/blend.cpp)
tessera_stage(texture texture/sampler.cpp)
tessera_stage(blit blit/texel_copy.cpp blit/mipmaps.cpp blit/resolve.cpp blit/resolve_simd.cpp blit/accumulate.cpp)
tessera_stage(device device/device.cpp device/draw_validation.cpp device/front_end.cpp device/back_end.cpp)

add_library(tessera STATIC
  $<TARGET_OBJECTS:tessera_core> $<TARGET_OBJECTS:tessera_vertex>
  $<TARGET_OBJECTS:tessera_assemble> $<TARGET_OBJECTS:tessera_clip>
  $<TARGET_OBJECTS:tessera_setup> $<TARGET_OBJECTS:tessera_bin>
  $<TARGET_OBJECTS:tessera_raster> $<TARGET_OBJECTS:tessera_output>
  $<TARGET_OBJECTS:tessera_texture> $<TARGET_OBJECTS:tessera_blit>
  $<TARGET_OBJECTS:tessera_device>)
add_library(tessera::tessera ALIAS tessera)
target_include_directories(tessera PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# PUBLIC and exported (cmake/TesseraInstall.cmake): code compiled against the
# installed package, users' shaders included, gets the same image flags.
target_link_libraries(tessera PUBLIC PkgConfig::HWY Threads::Threads
  tessera_image_flags)

# OpenEXR environment maps through Debian's tinyexr (present/hdr_image.cpp).
find_package(tinyexr REQUIRED)
add_library(tessera_present STATIC present/png.cpp present/image16.cpp present/image_texture.cpp present/jpeg.cpp
  present/image_load.cpp present/whole_file.cpp present/hdr_image.cpp
  present/bitmap_font.cpp present/text.cpp)
add_library(tessera::present ALIAS tessera_present)
target_include_directories(tessera_present PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tessera_present PUBLIC tessera PRIVATE PkgConfig::SPNG PkgConfig::JPEG
  tinyexr::tinyexr tessera_warnings)

# Windows to present frames in (present/window_sdl.cpp, window.hpp): SDL2's
# video subsystem and the window system's software framebuffer.
if(TESSERA_BUILD_VIEWER)
  find_package(SDL2 CONFIG)
  if(NOT TARGET SDL2::SDL2)
    message(FATAL_ERROR "The viewer needs SDL2: install libsdl2-dev (scripts/install-deps.sh does), "
                        "or configure with -DTESSERA_BUILD_VIEWER=OFF")
  endif()
  add_library(tessera_window STATIC present/window_sdl.cpp)
  add_library(tessera::window ALIAS tessera_window)
  target_include_directories(tessera_window PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  target_link_libraries(tessera_window PUBLIC tessera_present PRIVATE SDL2::SDL2 tessera_warnings)
endif()

# Scenes from files (docs/architecture.md's src/scene): glTF 2.0 through
# Debian's tinygltf, OBJ and MTL through the loader's own parsers, animation
# and posing. On top
# of the pipeline and the present library; the renderer of a loaded scene
# and its shader are tessera_scene_render (it compiles shader kernels, so
# the loaders' tests need not).
find_package(TinyGLTF REQUIRED)
add_library(tessera_scene STATIC scene/gltf_loader.cpp scene/gltf_glb.cpp scene/gltf_accessors.cpp
  scene/gltf_convert.cpp scene/gltf_convert_mesh.cpp scene/tangents.cpp scene/obj_loader.cpp
  scene/obj_parser.cpp scene/mtl_parser.cpp
  scene/animation.cpp scene/load_scene.cpp scene/environment.cpp)
# The built-in procedural sky, beside the environment lighting it feeds.
target_sources(tessera_scene PRIVATE scene/sky.cpp)
add_library(tessera::scene ALIAS tessera_scene)
target_include_directories(tessera_scene PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tessera_scene PUBLIC tessera tessera_present
  PRIVATE TinyGLTF::TinyGLTF tessera_image_flags tessera_warnings)

add_library(tessera_scene_render STATIC scene/scene_render.cpp scene/builtin_scene.cpp scene/pbr_shader.cpp scene/phong_shader.cpp
  scene/scene_upload.cpp scene/scene_camera.cpp scene/scene_lights.cpp
  scene/sky_shader.cpp
  scene/flat_gouraud_shaders.cpp)
add_library(tessera::scene_render ALIAS tessera_scene_render)
target_include_directories(tessera_scene_render PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tessera_scene_render PUBLIC tessera_scene tessera_post tessera tessera_present
  PRIVATE tessera_image_flags tessera_warnings)

# Full-frame passes after a frame is rendered (docs/architecture.md's src/post),
# each a full-screen draw through the pipeline: the output transform
# (exposure, tone curve, sRGB) first. Its shader compiles per SIMD target.
add_library(tessera_post STATIC post/post.cpp post/tone_map.cpp)
add_library(tessera::post ALIAS tessera_post)
target_include_directories(tessera_post PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(tessera_post PUBLIC tessera
  PRIVATE tessera_image_flags tessera_warnings)

# The viewer's logic apart from any window (src/viewer): what its keys and
# mouse do (an orbit camera and the live settings), its overlay, and the
# filter names the command line shares; the tests drive it with events of
# their own, and `tessera view` adds the window.
add_library(tessera_viewer STATIC viewer/viewer_controls.cpp viewer/viewer_overlay.cpp)
target_include_directories(tessera_viewer PUBLIC ${PROJECT_SOURCE_DIR}/src/viewer)
target_link_libraries(tessera_viewer PUBLIC tessera_scene_render tessera_present PRIVATE tessera_warnings)
