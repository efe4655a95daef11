#!/usr/bin/env bash
# Installs from Debian 12 (bookworm) packages what the OpenGL reference
# benchmark (bench/reference, tessera-gl-reference) needs to build and run
# headless on Mesa's llvmpipe: compiler, CMake, Ninja, pkg-config, the EGL and
# OpenGL headers and libraries, Mesa's EGL and llvmpipe drivers, and libspng,
# through install-deps.sh (which has the rest and does the installing).
set -euo pipefail

# libegl-dev: egl.pc and EGL headers; libopengl-dev: opengl.pc (libOpenGL,
# GL without GLX); libgl-dev: GL/glcorearb.h; libegl-mesa0: Mesa's EGL with
# the surfaceless platform; libgl1-mesa-dri: the gallium drivers, llvmpipe
# among them. The compiler, CMake and libspng come with install-deps.sh.
packages=(libegl-dev libopengl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri)

exec bash "$(dirname "$0")/install-deps.sh" "${packages[@]}"
