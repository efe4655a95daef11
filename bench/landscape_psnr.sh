#!/usr/bin/env bash
# Image quality of the four landscape_* scenes (docs/benchmarks.md) at
# 1920 x 1080: renders each with `tessera bench --png-dir` and scores it
# against the ground truth bench/gt_landscape.png with landscape_bands.py
# (whole image, near half, far band), printing its Markdown table. Measures,
# does not test: not part of ctest.
#
# usage: bench/landscape_psnr.sh [--tessera BIN] [--truth GT.png] [--out DIR]
#   --tessera  the tessera command (default: build/release/apps/tessera/tessera)
#   --truth    the ground truth (default: bench/gt_landscape.png)
#   --out      where the rendered PNGs go (default: a temporary folder, removed)
set -euo pipefail

usage() {
  sed -n '8,11s/^# \{0,1\}//p' "${BASH_SOURCE[0]}" >&2
  exit 2
}

bench=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(dirname "$bench")
tessera=$repo/build/release/apps/tessera/tessera
gt=$bench/gt_landscape.png
out=
while [[ $# -gt 0 ]]; do
  case $1 in
    -h|--help) usage ;;
    --tessera) tessera=${2:?--tessera takes a path}; shift 2 ;;
    --truth) gt=${2:?--truth takes a path}; shift 2 ;;
    --out) out=${2:?--out takes a folder}; shift 2 ;;
    *) echo "landscape_psnr.sh: unknown argument '$1'" >&2; usage ;;
  esac
done

[[ -f $gt ]] || { echo "landscape_psnr.sh: no ground truth at '$gt'" >&2; exit 1; }
[[ -x $tessera ]] || { echo "landscape_psnr.sh: no tessera command at '$tessera' (build the release preset, or pass --tessera)" >&2; exit 1; }

if [[ -z $out ]]; then
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi

scenes=(landscape_nearest landscape_bilinear landscape_trilinear landscape_aniso16)
# Two frames and no minimum time: only the last frame's image is wanted.
"$tessera" bench --scene "$(IFS=,; echo "${scenes[*]}")" --frames 2 --min-seconds 0 --png-dir "$out" >&2
pngs=()
for s in "${scenes[@]}"; do pngs+=("$out/$s.png"); done
python3 "$bench/landscape_bands.py" "$gt" "${pngs[@]}" --markdown
