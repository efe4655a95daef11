#!/usr/bin/env bash
# Regenerates every golden image under tests/golden (tests/golden/README.md):
# builds the tests labelled golden in BUILD_DIR (default build/release,
# configured with the release preset when absent), runs them with
# TESSERA_UPDATE_GOLDENS=1 so that they write their goldens instead of
# comparing, and lists the images that changed, for review before commit.
# usage: scripts/update-goldens.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build=${1:-build/release}
if [[ ! -f $build/CTestTestfile.cmake ]]; then
  if [[ $build != build/release ]]; then
    echo "update-goldens.sh: '$build' is not a configured build folder" >&2
    exit 2
  fi
  cmake --preset release
fi
# Each golden test is a target of its own name (tests/CMakeLists.txt).
mapfile -t tests < <(ctest --test-dir "$build" -N -L golden | sed -n 's/^ *Test *#[0-9]*: *//p')
if [[ ${#tests[@]} -eq 0 ]]; then
  echo "update-goldens.sh: no test labelled golden in '$build' (built with TESSERA_BUILD_TESTS=ON?)" >&2
  exit 1
fi
cmake --build "$build" --target "${tests[@]}"
TESSERA_UPDATE_GOLDENS=1 ctest --test-dir "$build" -L golden --output-on-failure
echo "Goldens changed (review each before committing):"
git status --short -- tests/golden
