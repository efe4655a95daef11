#!/usr/bin/env bash
# Builds Tessera (release preset: library, apps, tests, benchmarks) and runs
# the whole test suite, printing ctest's summary. Exits non-zero if a step or
# a test fails. The README's test command; .ci/run calls it too.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release
ctest --preset release
