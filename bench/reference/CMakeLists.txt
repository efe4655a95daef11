# tessera-gl-reference: renders the benchmark scenes (docs/benchmarks.md)
# through OpenGL on Mesa's llvmpipe (headless EGL), so Tessera's figures and images have a
# reference. A standalone project, not part of the main build or ctest:
#   cmake -S bench/reference -B build/gl-reference -G Ninja -DCMAKE_BUILD_TYPE=Release
#   cmake --build build/gl-reference
# scripts/install-llvmpipe.sh installs what it needs.
cmake_minimum_required(VERSION 3.22)
project(tessera_gl_reference LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
# libOpenGL (GL without GLX): every core entry point is exported by glvnd's
# libOpenGL, so no loader is needed once an EGL context is current.
pkg_check_modules(OPENGL REQUIRED IMPORTED_TARGET opengl)
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)

add_executable(tessera-gl-reference gl_reference.cpp)
target_compile_options(tessera-gl-reference PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
# The crate texture and vertex data are computed on the CPU; keep them the
# same bits as Tessera computes them (no FMA contraction, no fast-math).
target_compile_options(tessera-gl-reference PRIVATE -ffp-contract=off -fno-fast-math)
target_compile_definitions(tessera-gl-reference PRIVATE GL_GLEXT_PROTOTYPES)
target_link_libraries(tessera-gl-reference PRIVATE PkgConfig::EGL PkgConfig::OPENGL PkgConfig::SPNG)
