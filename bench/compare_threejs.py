#!/usr/bin/python3
"""Tessera against three.js on llvmpipe, the same glTF models side by side.

Renders each scene_* benchmark model (`tessera bench --list`) in Tessera and
in three.js r187 (bench/threejs, in headless Chromium whose WebGL 2 runs on
Mesa's llvmpipe through ANGLE's GL/EGL backend), alternately, round after
round, with the same camera, background, tone mapping and sample count.
Prints the median time per frame of each, their ratio and the overlap of the
two silhouettes, and writes both images side by side (Tessera left).

Install first with `bash bench/install-threejs.sh`. Python 3 standard
library only (the PNG reader and writer are below). Progress goes to stderr,
the report to stdout.
"""

import argparse
import base64
import datetime
import fnmatch
import http.server
import json
import os
import platform
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
import zlib

from png_io import decode_png, write_png_rgb

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
THREEJS_DIR = os.path.join(HERE, "threejs")
THREE_VERSION = "0.187.0"
DEFAULT_TESSERA = os.path.join(REPO, "build", "release", "apps", "tessera", "tessera")
DEFAULT_MODELS = os.path.join(REPO, "tests", "assets", "gltf")
DEFAULT_OUT = "/tmp/tessera_vs_threejs"
BUILD_TESSERA = "cmake --build build/release --target tessera_cli -j2"

# Tessera's model scenes (bench/scenes/model_scenes.cpp): name, model, samples.
# scene_builtin* are Tessera's own scene, which three.js cannot draw.
SCENES = [
    ("scene_damaged_helmet", "DamagedHelmet/glTF-Binary/DamagedHelmet.glb", 1),
    ("scene_damaged_helmet_msaa4", "DamagedHelmet/glTF-Binary/DamagedHelmet.glb", 4),
    ("scene_duck", "Duck/glTF-Binary/Duck.glb", 1),
    ("scene_duck_msaa4", "Duck/glTF-Binary/Duck.glb", 4),
    ("scene_cesium_man", "CesiumMan/glTF/CesiumMan.gltf", 1),
    ("scene_cesium_man_msaa4", "CesiumMan/glTF/CesiumMan.gltf", 4),
]

# ANGLE over Mesa's EGL and GL; without these Chromium picks SwiftShader.
# The rest keeps the browser quiet: no network but the page's own server.
CHROMIUM_FLAGS = [
    "--headless=new", "--no-sandbox", "--use-gl=angle", "--use-angle=gl-egl", "--ignore-gpu-blocklist",
    "--window-size=1920,1080", "--force-device-scale-factor=1", "--no-first-run", "--no-default-browser-check",
    "--disable-extensions", "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--disable-default-apps", "--disable-domain-reliability", "--disable-client-side-phishing-detection",
    "--disable-breakpad", "--no-pings", "--no-proxy-server", "--metrics-recording-only",
    "--disable-features=OptimizationHints,Translate,MediaRouter,AutofillServerCommunication",
    "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
]

BACKGROUND = 128     # #808080, both renderers' background
BACKGROUND_TOL = 2   # a pixel is the model's where any channel is further off than this
TESSERA_TIMEOUT_S = 600
CHROMIUM_KILL_WAIT_S = 5


class Failure(Exception):
    """An error the user can act on, printed as one line."""


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def load_png(path):
    with open(path, "rb") as f:
        data = f.read()
    try:
        return decode_png(data)
    except (ValueError, zlib.error) as e:
        raise Failure("%s: %s" % (path, e))


def side_by_side(left, right):
    """One RGB image, left then right, rows of the shorter one padded with the background."""
    height = max(left.height, right.height)
    width = left.width + right.width
    rows = []
    for img in (left, right):
        rgb, stride = img.rgb(), img.width * 3
        pad = bytes([BACKGROUND]) * stride
        rows.append([rgb[y * stride:(y + 1) * stride] if y < img.height else pad for y in range(height)])
    return width, height, b"".join(a + b for a, b in zip(*rows))


# ---- Silhouettes -------------------------------------------------------------

OFF_BACKGROUND = bytes(1 if abs(v - BACKGROUND) > BACKGROUND_TOL else 0 for v in range(256))


def silhouette(img):
    """The model's pixels as an integer with a 1 in the low bit of each pixel's byte."""
    n = img.channels
    mask = 0
    for c in range(3):
        mask |= int.from_bytes(img.pixels[c::n].translate(OFF_BACKGROUND), "little")
    return mask


def silhouette_iou(a, b):
    if (a.width, a.height) != (b.width, b.height):
        raise Failure("images differ in size: %dx%d against %dx%d" % (a.width, a.height, b.width, b.height))
    sa, sb = silhouette(a), silhouette(b)
    union = (sa | sb).bit_count()
    return {"iou": (sa & sb).bit_count() / union if union else 1.0, "tessera_pixels": sa.bit_count(),
            "threejs_pixels": sb.bit_count(), "shared_pixels": (sa & sb).bit_count(), "union_pixels": union}


# ---- Tessera -----------------------------------------------------------------

def tessera_scenes(tessera):
    try:
        p = subprocess.run([tessera, "bench", "--list"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=60)
    except OSError as e:
        raise Failure("cannot run %s: %s (build it: %s)" % (tessera, e.strerror, BUILD_TESSERA))
    if p.returncode != 0:
        raise Failure("%s bench --list failed: %s" % (tessera, p.stderr.strip()))
    found = {}
    for line in p.stdout.splitlines():
        fields = line.split(None, 1)
        if len(fields) == 2:
            found[fields[0]] = fields[1].strip()
    return found


def run_tessera(args, scene, png_dir):
    cmd = [args.tessera, "bench", "--threads", str(args.threads), "--scene", scene, "--json", "--png-dir", png_dir,
           "--models", args.models, "--frames", str(args.frames), "--min-seconds", str(args.min_seconds)]
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=TESSERA_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise Failure("tessera: no result after %d s: %s" % (TESSERA_TIMEOUT_S, " ".join(cmd)))
    if p.returncode != 0:
        raise Failure("tessera failed on %s: %s" % (scene, (p.stderr.strip().splitlines() or ["?"])[-1]))
    try:
        report = json.loads(p.stdout)
        row = next(s for s in report["scenes"] if s["scene"] == scene)
    except (ValueError, KeyError, StopIteration):
        raise Failure("tessera: no JSON result for %s in: %s" % (scene, p.stdout.strip()[:200]))
    if not row.get("available", True) or "ms_per_frame" not in row:
        raise Failure("tessera: scene %s is not available: %s" % (scene, row))
    return row


# ---- three.js in Chromium ----------------------------------------------------

class Server:
    """Serves bench/threejs at /threejs/ and the models at /models/ on
    127.0.0.1, and takes the page's POSTed results at /result."""

    TYPES = {".html": "text/html", ".js": "text/javascript", ".json": "application/json",
             ".glb": "model/gltf-binary", ".gltf": "model/gltf+json", ".bin": "application/octet-stream",
             ".png": "image/png", ".jpg": "image/jpeg", ".jpeg": "image/jpeg", ".ktx2": "image/ktx2"}

    def __init__(self, models_dir):
        self.roots = {"threejs": THREEJS_DIR, "models": os.path.abspath(models_dir)}
        self.results = {}
        self.cond = threading.Condition()
        server = self

        class Handler(http.server.BaseHTTPRequestHandler):
            def log_message(self, *a):
                pass

            def do_GET(self):
                path = urllib.parse.unquote(urllib.parse.urlsplit(self.path).path)
                parts = path.lstrip("/").split("/", 1)
                root = server.roots.get(parts[0])
                file = os.path.realpath(os.path.join(root, parts[1])) if root and len(parts) == 2 else None
                if (file is None or not file.startswith(os.path.realpath(root) + os.sep)
                        or not os.path.isfile(file)):
                    self.send_error(404)
                    return
                with open(file, "rb") as f:
                    body = f.read()
                self.send_response(200)
                self.send_header("Content-Type", server.TYPES.get(os.path.splitext(file)[1].lower(),
                                                                  "application/octet-stream"))
                self.send_header("Content-Length", str(len(body)))
                self.send_header("Cache-Control", "no-store")
                self.end_headers()
                self.wfile.write(body)

            def do_POST(self):
                if self.path != "/result":
                    self.send_error(404)
                    return
                body = self.rfile.read(int(self.headers.get("Content-Length", "0")))
                try:
                    result = json.loads(body)
                except ValueError:
                    self.send_error(400)
                    return
                self.send_response(204)
                self.end_headers()
                with server.cond:
                    server.results[result.get("token", "")] = result
                    server.cond.notify_all()

        self.httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.httpd.daemon_threads = True
        self.port = self.httpd.server_address[1]
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)
        self.thread.start()

    def wait(self, token, timeout, alive):
        """The result POSTed with `token`, or None after `timeout` s or once alive() is false."""
        deadline = time.monotonic() + timeout
        with self.cond:
            while token not in self.results:
                left = deadline - time.monotonic()
                if left <= 0 or not alive():
                    return None
                self.cond.wait(min(left, 0.5))
            return self.results.pop(token)

    def close(self):
        self.httpd.shutdown()
        self.httpd.server_close()


def kill_group(proc):
    """Ends Chromium and every process it started (its own process group)."""
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
        try:
            proc.wait(CHROMIUM_KILL_WAIT_S)
        except subprocess.TimeoutExpired:
            pass
    try:
        os.killpg(proc.pid, signal.SIGKILL)  # helpers that outlived the browser
    except (ProcessLookupError, PermissionError):
        pass
    try:
        proc.wait(CHROMIUM_KILL_WAIT_S)
    except subprocess.TimeoutExpired:
        pass


def run_threejs(args, server, model, samples, run_id, log_path):
    token = "%s-%d" % (run_id, time.monotonic_ns())
    query = urllib.parse.urlencode({"model": "/models/" + model, "aa": "1" if samples > 1 else "0", "warmup": 2,
                                    "frames": args.frames, "seconds": args.min_seconds, "token": token})
    url = "http://127.0.0.1:%d/threejs/index.html?%s" % (server.port, query)
    env = dict(os.environ, LP_NUM_THREADS=str(args.threads), GALLIUM_DRIVER="llvmpipe")
    profile = tempfile.mkdtemp(prefix="tessera-chromium-")
    try:
        with open(log_path, "ab") as chromium_log:
            chromium_log.write(("\n== %s %s\n" % (run_id, url)).encode())
            chromium_log.flush()
            try:
                proc = subprocess.Popen([args.chromium, *CHROMIUM_FLAGS, "--user-data-dir=" + profile, url], env=env,
                                        stdin=subprocess.DEVNULL, stdout=chromium_log, stderr=chromium_log,
                                        start_new_session=True)
            except OSError as e:
                raise Failure("cannot run %s: %s (install it: bash bench/install-threejs.sh)" % (args.chromium,
                                                                                                  e.strerror))
            try:
                result = server.wait(token, args.timeout, lambda: proc.poll() is None)
            finally:
                kill_group(proc)
    finally:
        shutil.rmtree(profile, ignore_errors=True)
    if result is None:
        raise Failure("three.js: no result for %s within %d s (Chromium exit status %s; see %s)"
                      % (model, args.timeout, proc.returncode, log_path))
    if not result.get("ok"):
        raise Failure("three.js failed on %s: %s" % (model, result.get("error", "?").splitlines()[0]))
    if not result.get("webgl2"):
        raise Failure("three.js: the page got no WebGL 2 context (%s)" % result.get("version"))
    if "llvmpipe" not in result.get("renderer", ""):
        raise Failure("three.js: WebGL runs on '%s', not llvmpipe" % result.get("renderer"))
    return result


def save_data_url(url, path):
    prefix = "data:image/png;base64,"
    if not url.startswith(prefix):
        raise Failure("three.js: the canvas gave no PNG data URL")
    with open(path, "wb") as f:
        f.write(base64.b64decode(url[len(prefix):]))


# ---- Report ------------------------------------------------------------------

def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def chromium_version(chromium):
    try:
        p = subprocess.run([chromium, "--version"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                           timeout=30)
        return p.stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"


def git_commit():
    try:
        p = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], stdout=subprocess.PIPE,
                           stderr=subprocess.DEVNULL, text=True, timeout=30)
        return p.stdout.strip() or "unknown"
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"


def model_label(model):
    return os.path.splitext(os.path.basename(model))[0]


def format_table(cases):
    head = ["model", "samples", "three.js ms", "Tessera ms", "three.js / Tessera", "silhouette IoU",
            "three.js 1st frame ms"]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join(["---"] * 2 + ["---:"] * (len(head) - 2)) + "|"]
    for c in cases:
        lines.append("| %s | %d | %.1f | %.1f | %.2f | %.3f | %.0f |" % (
            model_label(c["model"]), c["samples"], c["threejs_ms"], c["tessera_ms"], c["ratio"], c["iou"],
            c["threejs_first_ms"]))
    return "\n".join(lines)


# ---- Main --------------------------------------------------------------------

def select_scenes(patterns):
    if not patterns:
        return list(SCENES)
    wanted = [p.strip() for p in patterns.split(",") if p.strip()]
    chosen = [s for s in SCENES if any(fnmatch.fnmatchcase(s[0], p) for p in wanted)]
    for p in wanted:
        if not any(fnmatch.fnmatchcase(s[0], p) for s in SCENES):
            raise Failure("--scene %s matches none of: %s" % (p, ", ".join(s[0] for s in SCENES)))
    return chosen


def check_install(args):
    package = os.path.join(THREEJS_DIR, "node_modules", "three", "package.json")
    try:
        with open(package) as f:
            version = json.load(f).get("version")
    except (OSError, ValueError):
        version = None
    if version != THREE_VERSION:
        raise Failure("three %s is not installed in %s (found %s): run bash bench/install-threejs.sh"
                      % (THREE_VERSION, os.path.relpath(THREEJS_DIR), version))
    if shutil.which(args.chromium) is None:
        raise Failure("no %s: run bash bench/install-threejs.sh" % args.chromium)
    if not os.access(args.tessera, os.X_OK):
        raise Failure("no Tessera binary at %s: build it with %s" % (args.tessera, BUILD_TESSERA))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--tessera", default=DEFAULT_TESSERA, help="the tessera binary (default: %(default)s)")
    parser.add_argument("--chromium", default="chromium", help="the Chromium binary (default: %(default)s)")
    parser.add_argument("--models", default=DEFAULT_MODELS,
                        help="the glTF sample models' directory, for both renderers (default: %(default)s)")
    parser.add_argument("--scene", default="",
                        help="comma-separated scene names or shell patterns, e.g. 'scene_duck*' (default: every "
                             "model scene)")
    parser.add_argument("--rounds", type=int, default=3,
                        help="alternating rounds, Tessera then three.js per case; medians over them (default: 3)")
    parser.add_argument("--threads", type=int, default=2,
                        help="Tessera's --threads and llvmpipe's LP_NUM_THREADS (default: 2)")
    parser.add_argument("--frames", type=int, default=10, help="timed frames at least (default: 10)")
    parser.add_argument("--min-seconds", type=float, default=1.0, help="timed seconds at least (default: 1)")
    parser.add_argument("--timeout", type=int, default=600,
                        help="seconds to wait for one three.js run, Chromium's start to the page's result "
                             "(default: 600)")
    parser.add_argument("--out", default=DEFAULT_OUT,
                        help="the images, side-by-sides and results.json (default: %(default)s)")
    args = parser.parse_args()
    if args.rounds < 1 or args.threads < 1 or args.frames < 1:
        parser.error("--rounds, --threads and --frames must be at least 1")
    args.tessera = os.path.abspath(args.tessera)
    args.models = os.path.abspath(args.models)

    check_install(args)
    scenes = select_scenes(args.scene)
    listed = tessera_scenes(args.tessera)
    for name, model, _ in scenes:
        if not listed.get(name, "").startswith("available"):
            raise Failure("tessera has no available scene %s (`tessera bench --list`: %s)"
                          % (name, listed.get(name, "not listed")))
        if not os.path.isfile(os.path.join(args.models, model)):
            raise Failure("no model %s in %s" % (model, args.models))

    tessera_dir = os.path.join(args.out, "tessera")
    threejs_dir = os.path.join(args.out, "threejs")
    os.makedirs(tessera_dir, exist_ok=True)
    os.makedirs(threejs_dir, exist_ok=True)
    chromium_log = os.path.join(args.out, "chromium.log")
    open(chromium_log, "wb").close()

    runs = {name: {"tessera": [], "threejs": []} for name, _, _ in scenes}
    server = Server(args.models)
    try:
        for rnd in range(1, args.rounds + 1):
            for name, model, samples in scenes:
                log("round %d/%d %s: Tessera" % (rnd, args.rounds, name))
                runs[name]["tessera"].append(run_tessera(args, name, tessera_dir))
                log("round %d/%d %s: three.js" % (rnd, args.rounds, name))
                result = run_threejs(args, server, model, samples, "%s-%d" % (name, rnd), chromium_log)
                save_data_url(result.pop("png"), os.path.join(threejs_dir, name + ".png"))
                runs[name]["threejs"].append(result)
                log("  Tessera %.1f ms, three.js %.1f ms (first frame %.0f ms)"
                    % (runs[name]["tessera"][-1]["ms_per_frame"], result["ms_per_frame"], result["first_ms"]))
    finally:
        server.close()

    cases = []
    info = runs[scenes[0][0]]["threejs"][0]
    for name, model, samples in scenes:
        t_runs, j_runs = runs[name]["tessera"], runs[name]["threejs"]
        log("%s: comparing images" % name)
        ours = load_png(os.path.join(tessera_dir, name + ".png"))
        theirs = load_png(os.path.join(threejs_dir, name + ".png"))
        overlap = silhouette_iou(ours, theirs)
        width, height, rgb = side_by_side(ours, theirs)
        pair = os.path.join(args.out, name + "_side_by_side.png")
        write_png_rgb(pair, width, height, rgb)
        tessera_ms = statistics.median(r["ms_per_frame"] for r in t_runs)
        threejs_ms = statistics.median(r["ms_per_frame"] for r in j_runs)
        gl_samples = sorted({r["samples"] for r in j_runs})
        if gl_samples != [0 if samples == 1 else samples]:
            log("warning: %s asked for %d samples, WebGL's SAMPLES is %s" % (name, samples, gl_samples))
        cases.append({
            "scene": name, "model": model, "samples": samples, "threejs_gl_samples": gl_samples,
            "tessera_ms": tessera_ms, "threejs_ms": threejs_ms, "ratio": threejs_ms / tessera_ms,
            "threejs_first_ms": statistics.median(r["first_ms"] for r in j_runs),
            "iou": overlap["iou"], "silhouettes": overlap, "side_by_side": pair,
            "tessera_runs": t_runs, "threejs_runs": j_runs,
        })

    report = {
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "commit": git_commit(), "command": " ".join(sys.argv), "cpu": cpu_name(), "cpus": os.cpu_count(),
        "threads": args.threads, "rounds": args.rounds, "chromium": chromium_version(args.chromium),
        "chromium_flags": CHROMIUM_FLAGS, "three_revision": info.get("three"), "webgl_version": info.get("version"),
        "webgl_renderer": info.get("renderer"), "webgl_vendor": info.get("vendor"),
        "max_samples": info.get("max_samples"), "cases": cases,
    }
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(report, f, indent=1)

    print("%s, commit %s, %s, %d CPUs" % (report["date"], report["commit"], report["cpu"], report["cpus"]))
    print("%s; three.js r%s; WebGL: %s; %s" % (report["chromium"], report["three_revision"],
                                               report["webgl_renderer"], report["webgl_version"]))
    print("Tessera --threads %d, LP_NUM_THREADS=%d; median of %d round(s); WebGL SAMPLES with antialias: %s"
          % (args.threads, args.threads, args.rounds,
             ", ".join(str(c["threejs_gl_samples"][-1]) for c in cases if c["samples"] > 1) or "-"))
    print()
    print(format_table(cases))
    print()
    print("Images: %s (Tessera left, three.js right); numbers: %s"
          % (os.path.join(args.out, "*_side_by_side.png"), os.path.join(args.out, "results.json")))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Failure as e:
        print("compare_threejs.py: %s" % e, file=sys.stderr)
        sys.exit(1)
    except KeyboardInterrupt:
        sys.exit(130)
