#!/usr/bin/env bash
# Installs from Debian 12 (bookworm) packages what the OpenGL reference
# benchmark (bench/reference, tessera-gl-reference) needs to build and run
# headless on Mesa's llvmpipe: compiler, CMake, Ninja, pkg-config, the EGL and
# OpenGL headers and libraries, Mesa's EGL and llvmpipe drivers, and libspng.
# Does nothing when all are installed; uses sudo only when not run as root.
set -euo pipefail

# libegl-dev: egl.pc and EGL headers; libopengl-dev: opengl.pc (libOpenGL,
# GL without GLX); libgl-dev: GL/glcorearb.h; libegl-mesa0: Mesa's EGL with
# the surfaceless platform; libgl1-mesa-dri: the gallium drivers, llvmpipe
# among them; libspng-dev: the PNG writer.
packages=(
  build-essential cmake ninja-build pkg-config
  libegl-dev libopengl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libspng-dev
)

if ! command -v dpkg-query >/dev/null || ! command -v apt-get >/dev/null; then
  echo "install-llvmpipe.sh: no dpkg/apt-get here; this script targets Debian 12." >&2
  echo "Install the equivalents of these Debian packages yourself: ${packages[*]}" >&2
  exit 1
fi

missing=()
for pkg in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$pkg" 2>/dev/null || true)
  if [[ "$status" != installed ]]; then
    missing+=("$pkg")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-llvmpipe.sh: all packages for the OpenGL reference are installed."
  exit 0
fi

as_root=()
if [[ $(id -u) -ne 0 ]]; then
  if ! command -v sudo >/dev/null; then
    echo "install-llvmpipe.sh: not root and no sudo; as root, install: ${missing[*]}" >&2
    exit 1
  fi
  as_root=(sudo)
fi

echo "install-llvmpipe.sh: installing ${missing[*]}"
"${as_root[@]}" apt-get update
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y --no-install-recommends "${missing[@]}"
