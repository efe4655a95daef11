#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, builds the consumer project
# against it with find_package(tessera), and runs its two programs: the
# consumer's pixel check and the README's example, whose triangle must
# cover the image's centre with an opaque, non-black pixel.
# Usage: run.sh BUILD_DIR CONSUMER_SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
cmake -S "$src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log"
cmake --build "$work/build" >"$work/build.log"
"$work/build/consumer" "$work/consumer.png"
centre=$("$work/build/example" "$work/triangle.png")
echo "example: $centre"
if [[ ! $centre =~ ^centre\ pixel:\ ([0-9]+)\ ([0-9]+)\ ([0-9]+)\ 255$ ]] ||
   (( BASH_REMATCH[1] + BASH_REMATCH[2] + BASH_REMATCH[3] == 0 )) || [[ ! -s $work/triangle.png ]]; then
  echo "example: expected an opaque, non-black centre pixel and $work/triangle.png" >&2
  exit 1
fi
