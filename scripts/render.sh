#!/usr/bin/env bash
# Installs the dependencies, builds the release preset and renders the
# built-in scene to tessera.png at the top of the repository. The README's
# first command.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release
build/release/apps/tessera/tessera render -o tessera.png
if [[ ! -s tessera.png ]]; then
  echo "render.sh: tessera render wrote no image" >&2
  exit 1
fi
echo "Rendered the built-in scene to $PWD/tessera.png"
