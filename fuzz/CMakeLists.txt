# The scene loaders' libFuzzer targets, gltf_fuzz and obj_fuzz: a project
# of its own, which scripts/fuzz.sh configures with clang++-14. It compiles
# only what the loaders need, straight from ../src with the main build's
# image flags (cmake/TesseraFlags.cmake), so it fuzzes the same code, under
# libFuzzer's coverage, AddressSanitizer and UBSan; tinygltf is Debian's
# library, as in the main build. The pipeline and the Device are left out:
# loading never draws.
cmake_minimum_required(VERSION 3.22)
project(tessera_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "fuzz/ needs clang for libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++-14 "
    "(Debian's clang-14 and libclang-rt-14-dev), as scripts/fuzz.sh does")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

get_filename_component(TESSERA_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
include(${TESSERA_ROOT}/cmake/TesseraFlags.cmake)

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)
pkg_check_modules(JPEG REQUIRED IMPORTED_TARGET libjpeg)
find_package(TinyGLTF REQUIRED)

# Assertions stay on (no NDEBUG): a failed one is a finding. -O1 keeps
# stacks readable and runs several times faster than -O0.
set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(-O1 -gline-tables-only ${sanitize})
add_link_options(${sanitize})

add_library(tessera_fuzz_scene STATIC
  ${TESSERA_ROOT}/src/core/errors.cpp ${TESSERA_ROOT}/src/core/math.cpp
  ${TESSERA_ROOT}/src/present/png.cpp ${TESSERA_ROOT}/src/present/jpeg.cpp
  ${TESSERA_ROOT}/src/present/image_load.cpp ${TESSERA_ROOT}/src/present/whole_file.cpp
  ${TESSERA_ROOT}/src/present/image16.cpp
  ${TESSERA_ROOT}/src/scene/gltf_loader.cpp ${TESSERA_ROOT}/src/scene/gltf_glb.cpp
  ${TESSERA_ROOT}/src/scene/gltf_accessors.cpp ${TESSERA_ROOT}/src/scene/gltf_convert.cpp
  ${TESSERA_ROOT}/src/scene/gltf_convert_mesh.cpp ${TESSERA_ROOT}/src/scene/obj_loader.cpp
  ${TESSERA_ROOT}/src/scene/obj_parser.cpp ${TESSERA_ROOT}/src/scene/mtl_parser.cpp
  ${TESSERA_ROOT}/src/scene/tangents.cpp ${TESSERA_ROOT}/src/scene/animation.cpp)
# Coverage for libFuzzer in the library too, without its main().
target_compile_options(tessera_fuzz_scene PRIVATE -fsanitize=fuzzer-no-link)
target_include_directories(tessera_fuzz_scene PUBLIC ${TESSERA_ROOT}/include PRIVATE ${TESSERA_ROOT}/src)
target_link_libraries(tessera_fuzz_scene PUBLIC tessera_image_flags Threads::Threads
  PRIVATE TinyGLTF::TinyGLTF PkgConfig::SPNG PkgConfig::JPEG tessera_warnings)

foreach(target gltf_fuzz obj_fuzz)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE tessera_fuzz_scene tessera_warnings)
endforeach()
