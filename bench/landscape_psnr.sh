#!/usr/bin/env bash
# Image quality of the four landscape_* scenes (SCENES.md) at 1920 x 1080:
# renders each with `tessera bench --png-dir` and scores it against the
# ground truth gt_landscape.png with psnr_bands.py (whole image, near half,
# far band), printing psnr_bands.py's markdown table. Measures, does not
# test: not part of ctest, and no path outside the repository is assumed.
#
# usage: bench/landscape_psnr.sh GT.png [--tessera BIN] [--psnr-bands SCRIPT] [--out DIR]
#   GT.png        the ground truth (SCENES.md's gt_landscape.png)
#   --tessera     the tessera command (default: build/release/apps/tessera/tessera)
#   --psnr-bands  psnr_bands.py (default: the one beside GT.png)
#   --out         where the rendered PNGs go (default: a temporary folder, removed)
set -euo pipefail

usage() {
  sed -n '8,12s/^# \{0,1\}//p' "${BASH_SOURCE[0]}" >&2
  exit 2
}

[[ $# -ge 1 ]] || usage
[[ $1 == -h || $1 == --help ]] && usage
gt=$1
shift
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
tessera=$repo/build/release/apps/tessera/tessera
psnr_bands=$(dirname "$gt")/psnr_bands.py
out=
while [[ $# -gt 0 ]]; do
  case $1 in
    --tessera) tessera=${2:?--tessera takes a path}; shift 2 ;;
    --psnr-bands) psnr_bands=${2:?--psnr-bands takes a path}; shift 2 ;;
    --out) out=${2:?--out takes a folder}; shift 2 ;;
    *) echo "landscape_psnr.sh: unknown argument '$1'" >&2; usage ;;
  esac
done

[[ -f $gt ]] || { echo "landscape_psnr.sh: no ground truth at '$gt'" >&2; exit 1; }
[[ -x $tessera ]] || { echo "landscape_psnr.sh: no tessera command at '$tessera' (build the release preset, or pass --tessera)" >&2; exit 1; }
[[ -f $psnr_bands ]] || { echo "landscape_psnr.sh: no psnr_bands.py at '$psnr_bands' (pass --psnr-bands)" >&2; exit 1; }

if [[ -z $out ]]; then
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
fi

scenes=(landscape_nearest landscape_bilinear landscape_trilinear landscape_aniso16)
# Two frames and no minimum time: only the last frame's image is wanted.
"$tessera" bench --scene "$(IFS=,; echo "${scenes[*]}")" --frames 2 --min-seconds 0 --png-dir "$out" >&2
pngs=()
for s in "${scenes[@]}"; do pngs+=("$out/$s.png"); done
python3 "$psnr_bands" "$gt" "${pngs[@]}" --markdown
