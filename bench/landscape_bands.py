#!/usr/bin/env python3
"""Scores landscape_* images against the ground truth, band by band.

usage: landscape_bands.py GROUND_TRUTH.png IMAGE.png [IMAGE.png ...]
                          [--horizon-row N] [--markdown]

For each IMAGE, the PSNR over R, G and B (alpha ignored) against the ground
truth (bench/gt_landscape.png) in three bands of rows, row 0 at the top and
H the height: the whole image; the near band, the lower half (rows H/2 to
H-1); and the far band, from the horizon down to the middle (rows horizon to
H/2-1), where texture filters differ most. The horizon row is where the
landscape camera (fovy 60 degrees, 12 degrees below the horizon) puts the
horizon: floor(H/2 * (1 - tan 12 / tan 30)), 341 at 1080 rows.
PSNR = 10 log10(255^2 / MSE), "inf" for identical bands. Called by
bench/landscape_psnr.sh; standard library only (PNG decoding is
compare_llvmpipe.py's).
"""

import argparse
import math
import os
import sys
import zlib

sys.dont_write_bytecode = True  # leave no __pycache__ in bench/
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_llvmpipe import decode_png  # noqa: E402

FOVY_DEG = 60.0
PITCH_DEG = 12.0


def horizon_row(height):
    """The PNG row holding the horizon of the landscape camera."""
    ndc = math.tan(math.radians(PITCH_DEG)) / math.tan(math.radians(FOVY_DEG / 2.0))
    return int(math.floor(height / 2.0 * (1.0 - ndc)))


def bands(height, horizon):
    """name -> (first row, end row), the end excluded."""
    return {"whole": (0, height), "near": (height // 2, height), "far": (horizon, height // 2)}


def squared_error(truth, image, first, end):
    """Sum of squared R, G and B differences over rows first .. end-1."""
    total = 0
    for ch in range(3):
        a = truth.pixels[first * truth.width * truth.channels:end * truth.width * truth.channels][ch::truth.channels]
        b = image.pixels[first * image.width * image.channels:end * image.width * image.channels][ch::image.channels]
        if a != b:
            total += sum((x - y) * (x - y) for x, y in zip(a, b))
    return total


def psnr_db(sse, samples):
    if samples == 0:
        return math.nan
    if sse == 0:
        return math.inf
    return 10.0 * math.log10(255.0 * 255.0 * samples / sse)


def score(truth, image, row_bands):
    """name -> PSNR in dB of `image` against `truth` over each band."""
    if (truth.width, truth.height) != (image.width, image.height):
        raise ValueError("size %dx%d differs from the ground truth's %dx%d"
                         % (image.width, image.height, truth.width, truth.height))
    out = {}
    for name, (first, end) in row_bands.items():
        first, end = max(0, first), min(truth.height, end)
        rows = max(0, end - first)
        out[name] = psnr_db(squared_error(truth, image, first, end) if rows else 0, 3 * truth.width * rows)
    return out


def read(path):
    try:
        with open(path, "rb") as f:
            return decode_png(f.read())
    except (OSError, ValueError, zlib.error) as e:
        raise ValueError("%s: %s" % (path, getattr(e, "strerror", None) or e))


def db(value):
    return "inf" if math.isinf(value) else "%.2f" % value


def main(argv):
    p = argparse.ArgumentParser(description="PSNR of landscape_* images against the ground truth, by band.")
    p.add_argument("truth", metavar="GROUND_TRUTH.png")
    p.add_argument("images", metavar="IMAGE.png", nargs="+")
    p.add_argument("--horizon-row", type=int, default=None, metavar="N",
                   help="first row of the far band (default: the landscape camera's horizon)")
    p.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = p.parse_args(argv)
    try:
        truth = read(args.truth)
        horizon = horizon_row(truth.height) if args.horizon_row is None else args.horizon_row
        row_bands = bands(truth.height, horizon)
        near, far = row_bands["near"], row_bands["far"]
        if args.markdown:
            print("| image | whole PSNR (dB) | near PSNR (dB), rows %d-%d | far PSNR (dB), rows %d-%d |"
                  % (near[0], near[1] - 1, far[0], far[1] - 1))
            print("|---|---:|---:|---:|")
        for path in args.images:
            s = score(truth, read(path), row_bands)
            name = os.path.basename(path)
            if args.markdown:
                print("| %s | %s | %s | %s |" % (name, db(s["whole"]), db(s["near"]), db(s["far"])))
            else:
                print("%s whole_psnr_db=%s near_psnr_db=%s far_psnr_db=%s horizon_row=%d"
                      % (name, db(s["whole"]), db(s["near"]), db(s["far"]), horizon))
    except ValueError as e:
        print("landscape_bands.py: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
