#!/usr/bin/env python3
"""Times two builds of `tessera` on the benchmark scenes, alternately.

Runs `OLD bench --csv` and `NEW bench --csv` in turn, round after round,
optionally pinned to CPUs with taskset, and prints per scene the median
milliseconds per frame of each and their ratio (new over old). Alternating
puts a change in the machine's load on both builds; the ratio of medians
is what to read. Used to check that a change makes no scene slower.
"""

import argparse
import csv
import io
import shutil
import statistics
import subprocess
import sys


def run_bench(binary, args):
    cmd = [binary, "bench", "--csv", "--threads", str(args.threads), "--min-seconds", str(args.min_seconds)]
    if args.scene:
        cmd += ["--scene", args.scene]
    if args.simd:
        cmd += ["--simd", args.simd]
    if args.cpus:
        cmd = ["taskset", "-c", args.cpus] + cmd
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    times = {}
    for row in csv.reader(io.StringIO(out)):
        if len(row) < 3 or row[0] == "scene":
            continue
        times[row[0]] = float(row[2])
    return times


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("old", help="the tessera binary to compare against")
    p.add_argument("new", help="the tessera binary under test")
    p.add_argument("--rounds", type=int, default=5, help="runs of each build (default 5)")
    p.add_argument("--threads", type=int, default=1, help="tessera bench --threads (default 1)")
    p.add_argument("--scene", default="", help="scenes, comma-separated (default: all)")
    p.add_argument("--simd", default="", help="tessera bench --simd")
    p.add_argument("--min-seconds", type=float, default=0.5, help="timed seconds per scene and run (default 0.5)")
    p.add_argument("--cpus", default="", help="pin both builds to these CPUs (taskset -c), e.g. 0")
    args = p.parse_args()
    if args.cpus and shutil.which("taskset") is None:
        sys.exit("compare_builds.py: --cpus needs taskset (Debian package util-linux)")
    if args.rounds < 1:
        sys.exit("compare_builds.py: --rounds must be at least 1")

    runs = {"old": {}, "new": {}}
    for r in range(args.rounds):
        for side, binary in (("old", args.old), ("new", args.new)):
            for scene, ms in run_bench(binary, args).items():
                runs[side].setdefault(scene, []).append(ms)
        print(f"round {r + 1} of {args.rounds} done", file=sys.stderr)

    print(f"{'scene':22s} {'old ms':>9s} {'new ms':>9s} {'new/old':>8s}")
    for scene, old_times in runs["old"].items():
        new_times = runs["new"].get(scene)
        if not new_times:
            print(f"{scene:22s} {statistics.median(old_times):9.2f} {'-':>9s} {'-':>8s}")
            continue
        a, b = statistics.median(old_times), statistics.median(new_times)
        print(f"{scene:22s} {a:9.2f} {b:9.2f} {b / a:8.3f}")


if __name__ == "__main__":
    main()
