#!/usr/bin/python3
"""The browser page in a real browser (issue 25): Debian's chromium, headless, driven through
chromedriver by Debian's python3-selenium, against scripts/serve-web's server.

Checks, each against a reference:
  - the first simulated frame of the default scene (threaded page) against the desktop build's
    headless run, one thread: the particle count, steps and time exactly, the compression and kinetic
    energy within TOLERANCES (the same code; see there for what differs);
  - frame N on both pages (threaded: cross-origin isolated; single-thread: ?threads=1), each the build
    asked for: their figures equal, to the printed digit (one WASM build with and one without threads:
    the solver's results do not depend on its threads);
  - each page's canvas at frame N (panel hidden) against the desktop's EGL frame N at the same size and
    drawing mode, within MEAN_ABS_MAX and FAR_OFF_FRACTION_MAX;
  - no console errors;
  - a bad URL parameter shows the desktop's one-line message, and the page goes on with the default
    scene.
Prints what it measured; exit 0 when every check holds.

usage: page_test.py BUILD_WEB_DIR SPHDEMO_BINARY WORK_DIR
"""
import csv
import json
import os
import re
import subprocess
import sys
import time

from PIL import Image, ImageChops, ImageStat
from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service

FRAME = 30               # simulated frames: half a second of splash's collapse
SIZE = (640, 360)
WAIT_S = 300             # a guard against a hung page, not a measurement
# The page and the desktop run the same solver on the same input, but their floating point differs:
# the desktop build (-march=native) fuses multiply-adds and sums its SIMD reductions over 8 lanes, WASM
# SIMD128 over 4 lanes without FMA. (Built without -march=native, SPHDEMO_NATIVE=OFF, the desktop gives
# the page's figures to the last printed digit: measured.) After one frame the figures differ in the
# 4th digit (measured: compression avg 0.07 %, max 0.35 %, kinetic energy 0.013 %); the splash then
# amplifies it (by frame 30 the steps of a frame and the fastest spray differ), so frame 1 is the one
# compared with the desktop's numbers.
TOLERANCES = {"compression_avg_pct": 0.005, "compression_max_pct": 0.01, "kinetic_energy_J": 0.002, "max_speed_mps": 0.002}
# The canvas against the desktop's frame N: SwiftShader against llvmpipe, and the state's small
# differences above. Measured: see the test's output (mean |difference| and far-off pixels).
MEAN_ABS_MAX = 8.0
FAR_OFF_FRACTION_MAX = 0.05


def fail(what):
    print("page_test: FAIL: " + what, flush=True)
    sys.exit(1)


def start_server(root):
    env = dict(os.environ, SERVE_WEB_QUIET="1")
    server = subprocess.Popen(["/usr/bin/python3", os.path.join(root, "scripts", "serve-web"), "0"],
                              stdout=subprocess.PIPE, text=True, env=env)
    line = server.stdout.readline()
    m = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
    if not m:
        server.kill()
        fail("serve-web did not print its address: " + line)
    return server, m.group(0)


def browser(downloads=None, extra=()):
    o = Options()
    for a in extra:
        o.add_argument(a)
    if downloads:
        o.add_experimental_option("prefs", {"download.default_directory": downloads, "download.prompt_for_download": False})
    o.binary_location = "/usr/bin/chromium"
    for a in ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
              "--disable-background-networking", "--disable-component-update", "--disable-sync",
              "--window-size=1000,700", "--enable-unsafe-swiftshader", "--use-angle=swiftshader"]:
        o.add_argument(a)
    o.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)


def wait_for_line(d, pattern):
    t0 = time.time()
    while time.time() - t0 < WAIT_S:
        for line in d.execute_script("return window.sphdemoLog || []"):
            if re.search(pattern, line):
                return line, time.time() - t0
        stopped = d.execute_script("return document.getElementById('message').textContent")
        if stopped.startswith("sphdemo stopped") or "stopped: " in stopped and "stopped at" not in stopped:
            fail("the page stopped: " + stopped)
        time.sleep(0.5)
    fail("no line matching %r within %d s; the page said: %s" % (pattern, WAIT_S, d.execute_script("return window.sphdemoLog")))


def figures(line):
    return dict(re.findall(r"(\w+)=([^ ]+)", line))


def console_errors(d):
    return [e["message"] for e in d.get_log("browser") if e["level"] == "SEVERE"]


def png_size(path):
    with Image.open(path) as im:
        return im.size


def compare_images(page_png, desktop_png):
    """Mean |difference| per channel (of 255) and the fraction of pixels off by more than 64 in some channel."""
    with Image.open(page_png) as p, Image.open(desktop_png) as q:
        a, b = p.convert("RGB"), q.convert("RGB")
    if a.size != b.size:
        fail("the canvas is %dx%d, the desktop frame %dx%d" % (a.size + b.size))
    diff = ImageChops.difference(a, b)
    n = a.size[0] * a.size[1]
    mean = sum(ImageStat.Stat(diff).sum) / (3 * n)
    far = sum(1 for px in diff.getdata() if max(px) > 64) / n
    return mean, far


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    build_web, sphdemo, work = sys.argv[1:]
    root = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    os.makedirs(work, exist_ok=True)
    # the desktop's frames 1 .. N: its stats rows, and its EGL frames drawn as the page draws
    desktop = os.path.join(work, "desktop")
    subprocess.run([sphdemo, "--headless", "splash", "--frames", str(FRAME), "--threads", "1", "--render", "water",
                    "--water-quality", "full", "--size", "%dx%d" % SIZE, "--out", desktop], check=True,
                   stdout=subprocess.DEVNULL)
    rows = {r["frame"]: r for r in csv.DictReader(open(os.path.join(desktop, "stats.csv")))}
    desktop_png = os.path.join(desktop, "frame_%05d.png" % FRAME)

    server, address = start_server(root)
    downloads = os.path.join(work, "downloads")
    os.makedirs(downloads, exist_ok=True)
    for f in os.listdir(downloads):
        os.remove(os.path.join(downloads, f))
    d = browser(downloads)
    ok = True

    def check(good, what):
        nonlocal ok
        if not good:
            ok = False
            print("page_test: FAIL: " + what, flush=True)

    def run(query, frame, name):
        d.get(address + query)
        line, seconds = wait_for_line(d, r"stopped at frame %d:" % frame)
        build = d.execute_script("return window.sphdemoBuild")
        print("page_test: %s page (%s, crossOriginIsolated %s): frame %d after %.1f s: %s" %
              (name, build, d.execute_script("return window.crossOriginIsolated"), frame, seconds, line.split(": ", 1)[1]))
        check(build == ("sphdemo-mt" if name == "threaded" else "sphdemo-st"), "the %s page loaded %s" % (name, build))
        errors = console_errors(d)
        check(not errors, "console errors: %s" % errors)
        return figures(line)

    try:
        view = "&size=%dx%d&render=water&water-quality=full&press=Tab@0" % SIZE
        # frame 1 against the desktop's numbers
        got, want = run("?stop-at=1" + view, 1, "threaded"), rows["1"]
        for key in ["particles", "steps", "time_s"]:
            check(got[key] == want[key], "frame 1: %s %s against the desktop's %s" % (key, got[key], want[key]))
        for key, tol in TOLERANCES.items():
            rel = abs(float(got[key]) - float(want[key])) / abs(float(want[key]))
            print("page_test:   frame 1: %s %s against the desktop's %s: %.3f %% apart (allowed %.1f %%)" %
                  (key, got[key], want[key], 100 * rel, 100 * tol))
            check(rel <= tol, "frame 1: %s too far from the desktop's" % key)
        # frame N on both pages: the same figures, and a canvas like the desktop's frame
        pages = {}
        for name, extra in [("threaded", ""), ("single-thread", "&threads=1")]:
            pages[name] = run("?stop-at=%d%s%s" % (FRAME, view, extra), FRAME, name)
            shot = os.path.join(work, "%s.png" % name)
            d.find_element("id", "canvas").screenshot(shot)
            mean, far = compare_images(shot, desktop_png)
            print("page_test:   canvas against the desktop's EGL frame %d: mean |difference| %.2f of 255, %.2f %% of pixels "
                  "off by > 64 (allowed %.1f, %.0f %%)" % (FRAME, mean, 100 * far, MEAN_ABS_MAX, 100 * FAR_OFF_FRACTION_MAX))
            check(mean <= MEAN_ABS_MAX and far <= FAR_OFF_FRACTION_MAX,
                  "the %s canvas differs from the desktop's frame (%s, %s)" % (name, shot, desktop_png))
        # the page's downloads: its screenshot (a PNG of the canvas's size) and stats.csv (a row per frame up to N)
        for button in ["shot", "stats"]:
            d.find_element("id", button).click()
        t0 = time.time()
        while time.time() - t0 < 30 and len([f for f in os.listdir(downloads) if not f.endswith(".crdownload")]) < 2:
            time.sleep(0.5)
        got_files = sorted(os.listdir(downloads))
        shots = [f for f in got_files if f.startswith("screenshot_") and f.endswith(".png")]
        check(len(shots) == 1 and "stats.csv" in got_files, "downloads: %s (want a screenshot and stats.csv)" % got_files)
        if shots:
            w, h = png_size(os.path.join(downloads, shots[0]))
            check((w, h) == SIZE, "the downloaded screenshot is %dx%d, the canvas %dx%d" % (w, h, SIZE[0], SIZE[1]))
        if "stats.csv" in got_files:
            page_rows = list(csv.DictReader(open(os.path.join(downloads, "stats.csv"))))
            frames = [int(r["frame"]) for r in page_rows]
            check(frames == list(range(1, FRAME + 1)), "the downloaded stats.csv has frames %s, want 1 .. %d" % (frames[:5], FRAME))
            if page_rows:
                last = page_rows[-1]
                check(all(last[k] == pages["single-thread"][k] for k in ["time_s", "steps", "particles", "compression_avg_pct"]),
                      "stats.csv's frame %d: %s; the page's line: %s" % (FRAME, last, pages["single-thread"]))
            print("page_test:   downloads: %s; stats.csv holds frames 1 .. %d" % (", ".join(got_files), frames[-1] if frames else 0))
        check(pages["threaded"] == pages["single-thread"],
              "frame %d: the threaded page's figures %s, the single-thread page's %s" % (FRAME, pages["threaded"], pages["single-thread"]))
        print("page_test:   frame %d: the two pages' figures are %s; the desktop's (-march=native): compression %s %%, "
              "kinetic energy %s J, %s steps" % (FRAME, "equal" if pages["threaded"] == pages["single-thread"] else "NOT equal",
                                                  rows[str(FRAME)]["compression_avg_pct"], rows[str(FRAME)]["kinetic_energy_J"],
                                                  rows[str(FRAME)]["steps"]))

        # every shipped scene loads and runs (the lecture's 64,000 particles take about a minute a frame
        # here, so it is left out); the panel's picker lists the same files
        scenes = sorted(f[:-5] for f in os.listdir(os.path.join(root, "assets", "scenes")) if f.endswith(".toml"))
        ran = []
        for scene in scenes:
            if scene == "lecture":
                continue
            d.get(address + "?scene=%s&stop-at=1&size=%dx%d" % (scene, SIZE[0], SIZE[1]))
            line, _ = wait_for_line(d, r"stopped at frame 1:")
            check(not console_errors(d), "%s: console errors: %s" % (scene, console_errors(d)))
            ran.append("%s (%s)" % (scene, figures(line)["particles"]))
        print("page_test: every shipped scene but the lecture runs in the page: %s" % ", ".join(ran))

        # a bad parameter: the desktop's line, then the default scene runs on
        bad = "solver.B=-5"
        said = subprocess.run([sphdemo, "splash", "--set", bad, "--check"], capture_output=True, text=True).stderr.strip()
        said = said.replace(os.path.join(root, "assets"), "/assets")
        d.get(address + "?set=%s&stop-at=3&size=%dx%d" % (bad, SIZE[0], SIZE[1]))
        first, _ = wait_for_line(d, r"^sphdemo: (?!stopped at)")
        check(first == said, "a bad parameter: the page said\n  %s\nthe desktop says\n  %s" % (first, said))
        print("page_test: a bad parameter: the page says: %s" % first)
        wait_for_line(d, r"stopped at frame 3:")
        print("page_test: ... and runs %s on" % d.execute_script("return document.title"))

        # no float colour buffers (as in a browser without EXT_color_buffer_float): the water falls
        # back to spheres, says so, and the scene runs on
        d.get(address + "?noext=EXT_color_buffer_float&render=water&stop-at=3&size=%dx%d" % SIZE)
        fallback, _ = wait_for_line(d, r"the water mode cannot draw here")
        wait_for_line(d, r"stopped at frame 3:")
        print("page_test: without EXT_color_buffer_float: %s" % fallback)
        check(not console_errors(d), "console errors without EXT_color_buffer_float: %s" % console_errors(d))
        # no WebGL2 at all: one clear line, nothing downloaded
        d.quit()
        d = browser(extra=["--disable-webgl"])
        d.get(address)
        time.sleep(2)
        said = d.execute_script("return document.getElementById('message').textContent")
        loaded = d.execute_script("return typeof window.Module")
        check("needs WebGL2" in said and loaded == "undefined", "without WebGL2 the page says %r (Module: %s)" % (said, loaded))
        print("page_test: without WebGL2: %s" % said)
    finally:
        d.quit()
        server.kill()
    if not ok:
        sys.exit(1)
    print("page_test: all checks hold")


if __name__ == "__main__":
    main()
