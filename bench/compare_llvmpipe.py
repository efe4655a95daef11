#!/usr/bin/env python3
"""Tessera against Mesa's llvmpipe, scene by scene, at each thread count.

Runs `tessera bench` and `tessera-gl-reference` (bench/reference) alternately
on every scene both have, takes the median of several runs, compares the two
images, and prints a table against the performance and image bars. Python 3
standard library only (the PNG decoder is below). Not part of ctest: it
measures, it does not test. Progress goes to stderr, the report to stdout.
"""

import argparse
import hashlib
import math
import os
import platform
import re
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import zlib

from png_io import decode_png

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_TESSERA = os.path.join("build", "release", "apps", "tessera", "tessera")
DEFAULT_REFERENCE = os.path.join("build", "gl-reference", "tessera-gl-reference")
BUILD_TESSERA = "cmake --preset release && cmake --build --preset release"
BUILD_REFERENCE = ("bash scripts/install-llvmpipe.sh && cmake -S bench/reference -B build/gl-reference "
                   "-G Ninja -DCMAKE_BUILD_TYPE=Release && cmake --build build/gl-reference "
                   "(see bench/reference/README.md)")
RUN_TIMEOUT_S = 1800  # one process, one scene; llvmpipe's slowest scene takes about 20 s

# The bars (the project's targets against llvmpipe).
SPEED_RATIO_BAR = 2.0      # Tessera's ms at most half of llvmpipe's
SCALING_BAR = 1.8          # 2 threads at least 1.8x faster than 1, on fill scenes
PSNR_BAR_DB = 40.0         # RGB PSNR against llvmpipe's image ...
OFF_SHARE_BAR = 0.001      # ... and at most 0.1% of pixels off by more than ...
OFF_THRESHOLD = 8          # ... 8 in any channel
IMAGE_CHECKED = ("depth_complexity", "many_tris")  # besides the fill_* scenes


class Failure(Exception):
    """An error the user can act on, printed as one line."""


def is_fill(scene):
    return scene.startswith("fill_")


# ---- PNG decoding -------------------------------------------------------------

_decoded = {}  # file digest -> Image: the same bytes are decoded once


def load_png(path):
    with open(path, "rb") as f:
        data = f.read()
    digest = hashlib.sha1(data).hexdigest()
    if digest not in _decoded:
        try:
            _decoded[digest] = decode_png(data)
        except (ValueError, zlib.error) as e:
            raise Failure("%s: %s" % (path, e))
    return _decoded[digest]


# ---- Image comparison ---------------------------------------------------------

OVER_THRESHOLD = bytes(1 if v > OFF_THRESHOLD else 0 for v in range(256))


def compare_images(ours, ref):
    """PSNR over RGB (dB), largest channel difference, and the number and
    share of pixels off by more than OFF_THRESHOLD in any channel."""
    if (ours.width, ours.height) != (ref.width, ref.height):
        raise Failure("images differ in size: %dx%d against %dx%d" % (ours.width, ours.height, ref.width, ref.height))
    pixels = ours.width * ours.height
    sq_sum = 0
    largest = 0
    over = 0
    for a, b in zip(ours.rgb_planes(), ref.rgb_planes()):
        if a == b:
            continue
        diff = bytes(map(abs, map(int.__sub__, a, b)))
        top = max(diff)
        largest = max(largest, top)
        # Squared error from the histogram of differences (one C-speed count
        # per value up to the largest) rather than a Python loop per pixel.
        for v in range(1, top + 1):
            sq_sum += v * v * diff.count(v)
        over |= int.from_bytes(diff.translate(OVER_THRESHOLD), "little")
    off_count = bin(over).count("1")
    mse = sq_sum / (3.0 * pixels)
    psnr = math.inf if mse == 0 else 10.0 * math.log10(255.0 * 255.0 / mse)
    return psnr, largest, off_count, off_count / pixels


# ---- Running the renderers ----------------------------------------------------

def run(cmd, env=None, what="", cpus=None):
    """Runs cmd; with `cpus` (a set of CPU numbers), only on those CPUs."""
    pin = (lambda: os.sched_setaffinity(0, cpus)) if cpus else None
    try:
        p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=RUN_TIMEOUT_S, preexec_fn=pin)
    except subprocess.TimeoutExpired:
        raise Failure("%s: no result after %d s: %s" % (what, RUN_TIMEOUT_S, " ".join(cmd)))
    except OSError as e:
        raise Failure("%s: cannot run %s: %s" % (what, cmd[0], e.strerror))
    if p.returncode != 0:
        last = (p.stderr.strip().splitlines() or ["exit status %d" % p.returncode])[-1]
        raise Failure("%s failed: %s" % (what, last))
    return p.stdout, p.stderr


def parse_csv(text, scene, what):
    """ms per frame, rate and unit of `scene` from scene,threads,ms_per_frame,rate,unit."""
    for line in text.splitlines():
        fields = line.strip().split(",")
        if len(fields) == 5 and fields[0] == scene:
            try:
                return float(fields[2]), float(fields[3]), fields[4]
            except ValueError:
                raise Failure("%s: no timing for %s (got '%s')" % (what, scene, line.strip()))
    raise Failure("%s: no CSV row for %s in its output" % (what, scene))


class Renderers:
    def __init__(self, args):
        self.tessera = args.tessera
        self.reference = args.reference
        self.timing = []
        if args.frames is not None:
            self.timing += ["--frames", str(args.frames)]
        if args.min_seconds is not None:
            self.timing += ["--min-seconds", args.min_seconds]
        self.gl_renderer = self.gl_version = None
        self.simd = None
        self.cpus = args.cpus

    def tessera_simd(self):
        """The SIMD target Tessera runs (the widest `tessera info` lists)."""
        try:
            out, _ = run([self.tessera, "info"], what="tessera info")
        except Failure:
            return "unknown"
        m = re.search(r"widest first:\s*(\S+)", out)
        return m.group(1) if m else "unknown"

    def tessera_scenes(self):
        out, _ = run([self.tessera, "bench", "--list"], what="tessera bench --list")
        available, missing = [], {}
        for line in out.splitlines():
            parts = line.split(None, 1)
            if not parts:
                continue
            rest = parts[1].strip() if len(parts) > 1 else ""
            if rest == "available":
                available.append(parts[0])
            else:
                missing[parts[0]] = rest
        return available, missing

    def reference_scenes(self):
        out, _ = run([self.reference, "--list"], what="tessera-gl-reference --list")
        return [line.strip() for line in out.splitlines() if line.strip()]

    def run_tessera(self, scene, threads, png_dir):
        cmd = [self.tessera, "bench", "--scene", scene, "--threads", str(threads), "--csv"] + self.timing
        if png_dir:
            cmd += ["--png-dir", png_dir]
        what = "tessera bench --scene %s --threads %d" % (scene, threads)
        out, _ = run(cmd, what=what, cpus=self.cpus)
        return parse_csv(out, scene, what)

    def run_reference(self, scene, threads, png_dir):
        cmd = [self.reference, "--scene", scene, "--csv"] + self.timing
        if png_dir:
            cmd += ["--png-dir", png_dir]
        env = dict(os.environ, LP_NUM_THREADS=str(threads))
        what = "LP_NUM_THREADS=%d tessera-gl-reference --scene %s" % (threads, scene)
        out, err = run(cmd, env=env, what=what, cpus=self.cpus)
        for line in err.splitlines():
            if line.startswith("renderer: "):
                self.gl_renderer = line[len("renderer: "):].strip()
            elif line.startswith("version: "):
                self.gl_version = line[len("version: "):].strip()
            elif "median of" in line:
                progress("  " + line.strip())
        return parse_csv(out, scene, what)


def progress(message):
    print(message, file=sys.stderr, flush=True)


# ---- Report -------------------------------------------------------------------

def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            info = f.read()
    except OSError:
        info = ""
    for key in ("model name", "Model", "Hardware", "cpu model"):
        m = re.search(r"^%s\s*:\s*(.+)$" % key, info, re.MULTILINE)
        if m:
            return m.group(1).strip()
    return platform.processor() or platform.machine()


def mesa_version(version):
    m = re.search(r"Mesa\s+(\S+)", version or "")
    return m.group(1) if m else "unknown"


def pass_miss(ok):
    return "PASS" if ok else "MISS"


def fmt_psnr(psnr):
    return "inf" if math.isinf(psnr) else "%.1f" % psnr


def print_table(headers, rows, markdown):
    if markdown:
        print("| " + " | ".join(headers) + " |")
        print("|" + "|".join("---" if i == 0 else "---:" for i in range(len(headers))) + "|")
        for r in rows:
            print("| " + " | ".join(r) + " |")
        return
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(headers)]
    line = lambda cells: "  ".join(c.ljust(w) if i == 0 else c.rjust(w) for i, (c, w) in enumerate(zip(cells, widths)))
    print(line(headers))
    print(line(["-" * w for w in widths]))
    for r in rows:
        print(line(r))


def image_checked(scene):
    return is_fill(scene) or scene in IMAGE_CHECKED


def git_commit():
    """The repository's commit, "+changes" when the tree differs from it."""
    try:
        head = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, text=True, timeout=30)
        dirty = subprocess.run(["git", "-C", REPO, "status", "--porcelain", "--untracked-files=no"],
                               stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    if head.returncode != 0:
        return "unknown"
    return head.stdout.strip() + (" +changes" if dirty.returncode == 0 and dirty.stdout.strip() else "")


def command_line(argv):
    """The command that reproduces this report, run from the repository top."""
    return "python3 " + " ".join(shlex.quote(a) for a in [os.path.join("bench", "compare_llvmpipe.py")] + argv)


def report(args, renderers, scenes, skipped, results, images):
    md = args.markdown
    heading = (lambda t: print("\n### " + t + "\n")) if md else (lambda t: print("\n" + t))
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    facts = [
        ("Date", time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(args.started))),
        ("Command", ("`%s`" if md else "%s") % command_line(args.argv)),
        ("Commit", git_commit()),
        ("Machine", "%s, %s" % (platform.system(), platform.release())),
        ("CPU", "%s (%d logical CPUs)" % (cpu_model(), os.cpu_count() or 0)),
        ("Tessera", "SIMD target %s" % renderers.simd),
        ("llvmpipe", "Mesa %s, %s" % (mesa_version(renderers.gl_version), renderers.gl_renderer or "renderer unknown")),
        ("Runs", "median of %d per scene and thread count; load average %.2f at the end" % (args.runs, load)),
    ]
    if args.cpus:
        facts.append(("Pinned", "both renderers on CPUs %s only" % ",".join(str(c) for c in sorted(args.cpus))))
    for label, value in facts:
        print("**%s:** %s  " % (label, value) if md else "%-9s %s" % (label + ":", value))
    print(("\n" if md else "") + "Tessera's N threads are all its threads, the caller included; llvmpipe's N is "
          "LP_NUM_THREADS, rasterizer threads besides the calling thread.")
    for name, why in skipped:
        print(("\nSkipped `%s`: %s" if md else "Skipped %s: %s") % (name, why))

    for threads in args.threads:
        heading("%d thread%s" % (threads, "" if threads == 1 else "s"))
        headers = ["scene", "Tessera ms", "llvmpipe ms", "x faster", "Tessera rate", "PSNR dB", "max diff",
                   ">8 px", "speed", "image"]
        rows = []
        for s in scenes:
            t_ms, t_rate, t_unit = results[("tessera", threads, s)]
            r_ms = results[("llvmpipe", threads, s)][0]
            psnr, largest, off, share = images[(threads, s)]
            ratio = r_ms / t_ms if t_ms > 0 else math.inf
            image_ok = psnr >= PSNR_BAR_DB and share <= OFF_SHARE_BAR
            rows.append([s, "%.2f" % t_ms, "%.2f" % r_ms, "%.2f" % ratio, "%.1f %s" % (t_rate, t_unit),
                         fmt_psnr(psnr), str(largest), "%d (%.3f%%)" % (off, 100.0 * share),
                         pass_miss(ratio >= SPEED_RATIO_BAR), pass_miss(image_ok) if image_checked(s) else "-"])
        print_table(headers, rows, md)

    if 1 in args.threads and 2 in args.threads:
        heading("Tessera 2 threads over 1")
        rows = []
        for s in scenes:
            one = results[("tessera", 1, s)][0]
            two = results[("tessera", 2, s)][0]
            speedup = one / two if two > 0 else math.inf
            rows.append([s, "%.2f" % one, "%.2f" % two, "%.2fx" % speedup,
                         pass_miss(speedup >= SCALING_BAR) if is_fill(s) else "-"])
        print_table(["scene", "1 thread ms", "2 threads ms", "speed-up", "scaling"], rows, md)

    print()
    print("Bars: speed PASS when Tessera takes at most half llvmpipe's time; scaling PASS when 2 threads are "
          "%.1fx faster than 1 (fill scenes); image PASS when PSNR >= %.0f dB and at most %.1f%% of pixels are off "
          "by more than %d (fill scenes, depth_complexity, many_tris)."
          % (SCALING_BAR, PSNR_BAR_DB, 100 * OFF_SHARE_BAR, OFF_THRESHOLD))


# ---- Main ---------------------------------------------------------------------

def parse_args(argv):
    p = argparse.ArgumentParser(
        description="Compare Tessera with Mesa's llvmpipe on the reference benchmark scenes.")
    p.add_argument("--tessera", default=None, metavar="PATH",
                   help="the tessera command (default: %s under the repository)" % DEFAULT_TESSERA)
    p.add_argument("--reference", default=None, metavar="PATH",
                   help="tessera-gl-reference (default: %s under the repository)" % DEFAULT_REFERENCE)
    p.add_argument("--threads", default="1,2", metavar="LIST", help="thread counts, comma-separated (default: 1,2)")
    p.add_argument("--runs", type=int, default=3, metavar="N", help="runs of each renderer per scene (default: 3)")
    p.add_argument("--scene", default=None, metavar="LIST",
                   help="scenes, comma-separated (default: every scene both renderers have)")
    p.add_argument("--frames", type=int, default=None, metavar="N", help="passed on: timed frames at least")
    p.add_argument("--min-seconds", default=None, metavar="S", help="passed on: timed seconds at least")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="keep the images (DIR/<renderer>-<N>t/<scene>.png) and every run (DIR/runs.csv) here")
    p.add_argument("--markdown", action="store_true",
                   help="print the report as Markdown: the date, commit, machine and command line, then the tables")
    p.add_argument("--cpus", default=None, metavar="LIST",
                   help="run both renderers on these CPUs only, e.g. 0 or 0,1 or 0-3 (default: any): "
                        "on machines whose CPUs differ in speed, one-thread runs otherwise land on either")
    args = p.parse_args(argv)
    args.argv = list(argv)
    args.started = time.time()
    try:
        args.threads = [int(t) for t in args.threads.split(",") if t.strip()]
    except ValueError:
        p.error("--threads takes whole numbers separated by commas, not '%s'" % args.threads)
    if not args.threads or any(t < 1 or t > 256 for t in args.threads):
        p.error("--threads takes whole numbers from 1 to 256")
    args.threads = sorted(set(args.threads))
    if args.cpus is not None:
        cpus = set()
        try:
            for part in args.cpus.split(","):
                lo, _, hi = part.strip().partition("-")
                first, last = int(lo), int(hi) if hi else int(lo)
                if first < 0 or last < first:
                    raise ValueError
                cpus.update(range(first, last + 1))
        except ValueError:
            p.error("--cpus takes CPU numbers and ranges separated by commas (0,2-3), not '%s'" % args.cpus)
        available = os.sched_getaffinity(0)
        if not cpus <= available:
            p.error("--cpus names CPUs this process cannot run on: %s (it can use %s)"
                    % (",".join(str(c) for c in sorted(cpus - available)), ",".join(str(c) for c in sorted(available))))
        args.cpus = cpus
    if args.runs < 1:
        p.error("--runs must be at least 1")
    if args.frames is not None and args.frames < 1:
        p.error("--frames must be at least 1")
    if args.min_seconds is not None:
        try:
            if not 0 <= float(args.min_seconds) <= 3600:
                raise ValueError
        except ValueError:
            p.error("--min-seconds takes a number of seconds from 0 to 3600")
    return args


def find_binary(given, default, name, how):
    path = given if given is not None else os.path.join(REPO, default)
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        raise Failure("%s not found at %s; build it from the repository top with: %s%s"
                      % (name, path, how, "" if given is not None else " (or pass its path)"))
    return path


def choose_scenes(args, renderers):
    ours, missing = renderers.tessera_scenes()
    theirs = renderers.reference_scenes()
    known = list(dict.fromkeys(theirs + ours + list(missing)))
    wanted = known if args.scene is None else [s.strip() for s in args.scene.split(",") if s.strip()]
    scenes, skipped = [], []
    for s in wanted:
        if s not in known:
            raise Failure("unknown scene '%s'; the scenes are: %s" % (s, ", ".join(known)))
        if s not in ours:
            skipped.append((s, "Tessera does not have it yet (needs %s)" % missing[s].replace("unavailable: needs ", "")
                            if s in missing else "Tessera does not have it"))
        elif s not in theirs:
            skipped.append((s, "the reference does not have it"))
        else:
            scenes.append(s)
    if not scenes:
        raise Failure("no scene to compare: " + "; ".join("%s: %s" % sk for sk in skipped))
    return scenes, skipped


def main(argv):
    args = parse_args(argv)
    args.tessera = find_binary(args.tessera, DEFAULT_TESSERA, "Tessera (apps/tessera/tessera)", BUILD_TESSERA)
    args.reference = find_binary(args.reference, DEFAULT_REFERENCE, "tessera-gl-reference", BUILD_REFERENCE)
    renderers = Renderers(args)
    renderers.simd = renderers.tessera_simd()
    scenes, skipped = choose_scenes(args, renderers)

    out_dir = args.out if args.out is not None else tempfile.mkdtemp(prefix="compare_llvmpipe.")
    runs_log = []
    results, images = {}, {}
    try:
        for threads in args.threads:
            for s in scenes:
                times = {"tessera": [], "llvmpipe": []}
                last = {}
                # Alternate the two so that a change in the machine's load
                # during a scene falls on both; the image of the last run only.
                for r in range(args.runs):
                    final = r == args.runs - 1
                    for name in ("tessera", "llvmpipe"):
                        png_dir = os.path.join(out_dir, "%s-%dt" % (name, threads)) if final else None
                        runner = renderers.run_tessera if name == "tessera" else renderers.run_reference
                        ms, rate, unit = runner(s, threads, png_dir)
                        times[name].append(ms)
                        last[name] = (rate, unit)
                        runs_log.append((name, threads, s, r + 1, ms, rate, unit))
                    progress("%d thr %-18s run %d/%d: Tessera %.2f ms, llvmpipe %.2f ms"
                             % (threads, s, r + 1, args.runs, times["tessera"][-1], times["llvmpipe"][-1]))
                for name in times:
                    ms = statistics.median(times[name])
                    # The rate of the median time: work per frame is fixed.
                    rate, unit = last[name]
                    rate_ms = times[name][-1]
                    results[(name, threads, s)] = (ms, rate * rate_ms / ms, unit)
                ours = load_png(os.path.join(out_dir, "tessera-%dt" % threads, s + ".png"))
                ref = load_png(os.path.join(out_dir, "llvmpipe-%dt" % threads, s + ".png"))
                images[(threads, s)] = compare_images(ours, ref)
        if args.out is not None:
            with open(os.path.join(out_dir, "runs.csv"), "w") as f:
                f.write("renderer,threads,scene,run,ms_per_frame,rate,unit\n")
                for row in runs_log:
                    f.write("%s,%d,%s,%d,%.3f,%.2f,%s\n" % row)
    finally:
        if args.out is None:
            shutil.rmtree(out_dir, ignore_errors=True)
    report(args, renderers, scenes, skipped, results, images)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except Failure as e:
        print("compare_llvmpipe.py: %s" % e, file=sys.stderr)
        sys.exit(1)
    except KeyboardInterrupt:
        sys.exit(130)
