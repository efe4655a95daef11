#!/usr/bin/env bash
# Installs from Debian 12 (bookworm) packages everything Tessera needs to build
# and test: compiler, CMake, Ninja, pkg-config, Highway, libspng,
# libjpeg-turbo, GoogleTest, GoogleMock, Google Benchmark, git, SDL2 (the
# viewer's window), the XTEST client library, Xvfb and xauth (x11_drive, the
# window tests), and any
# further packages named as arguments (install-llvmpipe.sh passes its own).
# Does nothing when all are installed; uses sudo only when not run as root.
# Called by render.sh, test.sh, .ci/run and install-llvmpipe.sh.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libhwy-dev libspng-dev libjpeg62-turbo-dev libgtest-dev libgmock-dev libbenchmark-dev
  libtinygltf-dev libtinyexr-dev clang-14 libclang-rt-14-dev
  libsdl2-dev
  libxtst-dev xvfb xauth
  libcli11-dev
  "$@"
)

if ! command -v dpkg-query >/dev/null || ! command -v apt-get >/dev/null; then
  echo "install-deps.sh: no dpkg/apt-get here; these scripts target Debian 12." >&2
  echo "Install the equivalents of these Debian packages yourself: ${packages[*]}" >&2
  exit 0
fi

missing=()
for pkg in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$pkg" 2>/dev/null || true)
  if [[ "$status" != installed ]]; then
    missing+=("$pkg")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps.sh: all build dependencies are installed."
  exit 0
fi

as_root=()
if [[ $(id -u) -ne 0 ]]; then
  if ! command -v sudo >/dev/null; then
    echo "install-deps.sh: not root and no sudo; as root, install: ${missing[*]}" >&2
    exit 1
  fi
  as_root=(sudo)
fi

echo "install-deps.sh: installing ${missing[*]}"
"${as_root[@]}" apt-get update
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y --no-install-recommends "${missing[@]}"
