#!/usr/bin/env bash
# Installs what bench/compare_threejs.py needs, from Debian 12 packages and
# the npm registry: headless Chromium, Mesa's llvmpipe with EGL (Chromium's
# ANGLE draws WebGL 2 through it), Node's npm, and three.js pinned by
# bench/threejs/package-lock.json.
set -euo pipefail

cd "$(dirname "$0")"

# chromium: the browser; libgl1-mesa-dri: the gallium drivers, llvmpipe among
# them; libegl1, libegl-mesa0, libgles2: the EGL and GLES libraries ANGLE's
# GL backend loads; python3: the script's interpreter (standard library only).
packages=(chromium libgl1-mesa-dri libegl1 libegl-mesa0 libgles2 libgbm1 python3)
if ! command -v npm >/dev/null 2>&1; then
  packages+=(npm)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi

# The lock file pins three 0.187.0 and its integrity hash.
cd threejs
npm ci --no-audit --no-fund
