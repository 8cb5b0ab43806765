#!/usr/bin/python3
"""The viewer of `exosim animate` in a real headless Chromium (docs/viewer.md, "Tests").

  check_viewer.py example EXOSIM CONFIG WORKDIR [--format csv|jsonl|sto]
      run CONFIG, animate it, load the page offline and check: no console error, no network
      request, positions(t) = the run's x_i, y_i, z_i at every sample (1e-9), the rods'
      pixels in a screenshot at a fixed camera where their projections say and background
      elsewhere, play advances the time, a click on the scrubber sets it.
  check_viewer.py large EXOSIM CONFIG WORKDIR
      a 100,000-sample run: a bounded file, decimated by the documented rule, loading fast.
  check_viewer.py flags EXOSIM CONFIG WORKDIR
      a run cut short is marked as failed at its last state; poses below --singular flagged.
  check_viewer.py export EXOSIM CONFIG WORKDIR
      -o run.gif, run.mp4 and PNG frames at chosen times.
Exit 77 (skipped) without Chromium (or, for export, ffmpeg)."""

import csv
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser  # noqa: E402
from browser import check  # noqa: E402



def run(cmd, **kw):
    t0 = time.time()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    return p, time.time() - t0


def read_run(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    return head, [[float(v) for v in r] for r in rows[1:] if r]


def exosim_run(exosim, config, out, *extra):
    p, dt = run([exosim, "run", config, "-o", out, "--quiet", *extra])
    if p.returncode != 0:
        print(p.stderr)
        sys.exit("exosim run failed (exit %d)" % p.returncode)
    return dt


def animate(exosim, run_file, config, html, *extra):
    p, dt = run([exosim, "animate", run_file, "--config", config, "-o", html, *extra])
    if p.returncode != 0:
        print(p.stderr)
        sys.exit("exosim animate failed (exit %d)" % p.returncode)
    return p, dt


def static_offline(html_path):
    text = open(html_path, encoding="utf-8").read()
    check(not re.search(r"<(script|img|link|iframe|audio|video|source)\b[^>]*\b(src|href)\s*=", text, re.I),
          "the page refers to an external resource")
    check(not re.search(r"\b(fetch|XMLHttpRequest|WebSocket|importScripts)\s*\(", text),
          "the page's script makes a request")
    return len(text.encode())


def page_data(html_path):
    text = open(html_path, encoding="utf-8").read()
    m = re.search(r'<script id="exodyn-data" type="application/json">(.*?)</script>', text, re.S)
    return json.loads(m.group(1))


def load(b, html_path):
    url = "file://" + os.path.abspath(html_path)
    secs = b.navigate(url)
    ready = b.eval("!!(window.exodynViewer && window.exodynViewer.ready)")
    check(ready, "window.exodynViewer is not ready after the load event")
    return secs


def check_clean(b, html_path):
    errs = b.console_errors() + b.eval("exodynViewer.errors()")
    check(not errs, "console errors: %s" % errs)
    url = "file://" + os.path.abspath(html_path)
    other = [u for u in b.requests() if u != url and not u.startswith(url + "#")]
    check(not other, "network requests during load: %s" % other)


def check_positions(b, head, rows, stride=1):
    n = max(int(c[2:]) for c in head if re.fullmatch(r"x_\d+", c))
    cols = [(head.index("x_%d" % k), head.index("y_%d" % k), head.index("z_%d" % k)) for k in range(1, n + 1)]
    idx = list(range(0, len(rows), stride))
    if idx[-1] != len(rows) - 1:
        idx.append(len(rows) - 1)
    worst = 0.0
    for chunk in range(0, len(idx), 500):
        part = idx[chunk:chunk + 500]
        times = [rows[i][0] for i in part]
        got = b.eval("JSON.stringify(%s.map(function (t) { return exodynViewer.positions(t).distal; }))"
                     % json.dumps(times))
        got = json.loads(got)
        for i, d in zip(part, got):
            for k, (cx, cy, cz) in enumerate(cols):
                for a, c in enumerate((cx, cy, cz)):
                    worst = max(worst, abs(d[k][a] - rows[i][c]))
    check(worst <= 1e-9, "positions(t) differ from the run's x_i, y_i, z_i by %.3g > 1e-9" % worst)
    # between two samples: the linear interpolation
    if len(rows) > 2:
        i = len(rows) // 3
        tm = 0.5 * (rows[i][0] + rows[i + stride if i + stride < len(rows) else i][0])
        d = b.eval("exodynViewer.positions(%r).distal" % tm)
        lo = b.eval("exodynViewer.positions(%r).distal" % rows[i][0])
        check(all(math.isfinite(v) for p in d for v in p) and len(d) == len(lo), "positions between samples")
    print("positions: %d samples, %d links, largest difference %.3g m" % (len(idx), n, worst))
    return n


def color_dist(a, b):
    return max(abs(a[0] - b[0]), abs(a[1] - b[1]), abs(a[2] - b[2]))


def check_screenshot(b, n):
    info = b.eval("exodynViewer.info()")
    t = info["t0"] + 0.37 * (info["t1"] - info["t0"])
    b.eval("exodynViewer.set({grid: false, forces: false, trace: -1}); "
           "exodynViewer.setCamera({yaw: -0.6, pitch: 0.35}); exodynViewer.setTime(%r); true" % t)
    S = b.eval("exodynViewer.positions(%r)" % t)
    link_info = json.loads(b.eval("JSON.stringify(%s)" % "document.getElementById('exodyn-data') ? "
                                  "JSON.parse(document.getElementById('exodyn-data').textContent).links : []"))
    w, h, px = b.screenshot()
    bg = tuple(b.eval("exodynViewer.background()"))
    canvas = b.eval("(function(){var r=document.getElementById('scene').getBoundingClientRect();"
                    "return [r.left, r.top, r.right, r.bottom];})()")
    proj = lambda p: b.eval("exodynViewer.project(%s)" % json.dumps(p))
    segments, hits, tries, per_link = [], 0, 0, []
    for k in range(n):
        col = b.eval("exodynViewer.rodColor(%d, %r)" % (k, t))
        J, Dp = S["joint"][k], S["distal"][k]
        A, B = proj(J), proj(Dp)
        segments.append((A, B))
        com = link_info[k]["com_ratio"]
        ok = 0
        for f in [0.15 + 0.05 * q for q in range(15)]:
            if abs(f - com) < 0.15:
                continue
            p = [J[a] + f * (Dp[a] - J[a]) for a in range(3)]
            x, y, _ = proj(p)
            xi, yi = int(round(x)), int(round(y))
            if not (0 <= xi < w and 0 <= yi < h):
                continue
            tries += 1
            if color_dist(px[yi][xi], col) <= 24:
                ok += 1
                hits += 1
        per_link.append(ok)
    check(all(c > 0 for c in per_link), "a rod's colour is not seen where it is projected: matches per link %s"
          % per_link)
    check(tries > 0 and hits >= 0.6 * tries, "rod pixels: %d of %d sample points have the rod's colour" % (hits, tries))
    pts = [s[0] for s in segments] + [s[1] for s in segments] + [proj([0, 0, 0])]

    def near(x, y):
        for (A, B) in segments:
            ax, ay, bx, by = A[0], A[1], B[0], B[1]
            dx, dy = bx - ax, by - ay
            L2 = dx * dx + dy * dy
            u = 0 if L2 == 0 else max(0, min(1, ((x - ax) * dx + (y - ay) * dy) / L2))
            if math.hypot(x - ax - u * dx, y - ay - u * dy) < 30:
                return True
        return any(math.hypot(x - p[0], y - p[1]) < 30 for p in pts)
    total = bad = 0
    for yy in range(int(canvas[1]) + 4, int(canvas[3]) - 60, 13):
        for xx in range(int(canvas[0]) + 4, int(canvas[2]) - 4, 13):
            if xx > canvas[2] - 200 and yy < canvas[1] + 90:
                continue  # the legend
            if near(xx, yy):
                continue
            total += 1
            if color_dist(px[yy][xx], bg) > 3:
                bad += 1
    check(total > 100 and bad <= 0.005 * total,
          "background: %d of %d points away from the rods are not the background colour" % (bad, total))
    print("screenshot %dx%d: %d/%d rod points in the rod colour, %d/%d background points off" %
          (w, h, hits, tries, bad, total))


def check_play_and_scrub(b):
    info = b.eval("exodynViewer.info()")
    t0, t1 = info["t0"], info["t1"]
    b.eval("exodynViewer.pause(); exodynViewer.setLoop(false); exodynViewer.setSpeed(0.5); "
           "exodynViewer.setTime(%r); exodynViewer.play(); true" % t0)
    time.sleep(0.8)
    played = b.eval("exodynViewer.time()")
    playing = b.eval("exodynViewer.playing()")
    b.eval("exodynViewer.pause(); true")
    now = played
    check(played > t0 + 0.05 and played < t0 + 0.8, "play: the time went from %g to %g in 0.8 s at 0.5x" % (t0, played))
    check(playing or now >= t1, "play: stopped playing")
    r = b.eval("(function(){var r=document.getElementById('scrub').getBoundingClientRect();"
               "return [r.left, r.top, r.width, r.height];})()")
    b.click(r[0] + 0.75 * r[2], r[1] + 0.5 * r[3])
    time.sleep(0.1)
    now = b.eval("exodynViewer.time()")
    want = t0 + 0.75 * (t1 - t0)
    check(abs(now - want) <= 0.05 * (t1 - t0), "scrubber: a click at 75%% set t = %g, expected about %g" % (now, want))
    shown = b.eval("document.getElementById('time').textContent")
    check(("%.3f" % now) in shown, "the time display shows '%s' at t = %g" % (shown, now))
    print("play: t0 + %.3f s after 0.8 s at 0.5x; scrubber click -> t = %.4g (expected ~%.4g)" % (
        played - t0, now, want))


def check_camera_and_plot(b):
    """A drag rotates the orbit camera, the wheel zooms, reset restores it; a click on the
    energy plot sets the time."""
    b.eval("exodynViewer.view('reset'); true")
    c0 = b.eval("exodynViewer.camera()")
    r = b.eval("(function(){var r=document.getElementById('scene').getBoundingClientRect();"
               "return [r.left, r.top, r.width, r.height];})()")
    x, y = r[0] + 0.5 * r[2], r[1] + 0.5 * r[3]
    b.call("Input.dispatchMouseEvent", type="mousePressed", x=x, y=y, button="left", buttons=1, clickCount=1)
    for k in range(1, 5):
        b.call("Input.dispatchMouseEvent", type="mouseMoved", x=x + 20 * k, y=y + 5 * k, button="left", buttons=1)
    b.call("Input.dispatchMouseEvent", type="mouseReleased", x=x + 80, y=y + 20, button="left", buttons=0, clickCount=1)
    c1 = b.eval("exodynViewer.camera()")
    check(abs((c0["yaw"] - c1["yaw"]) - 0.8) < 1e-6 and abs((c1["pitch"] - c0["pitch"]) - 0.2) < 1e-6,
          "a drag of (80, 20) px turned the camera by yaw %g, pitch %g (expected -0.8, 0.2)" % (
              c1["yaw"] - c0["yaw"], c1["pitch"] - c0["pitch"]))
    b.call("Input.dispatchMouseEvent", type="mouseWheel", x=x, y=y, deltaX=0, deltaY=100)
    time.sleep(0.05)
    c2 = b.eval("exodynViewer.camera()")
    check(abs(c2["dist"] / c1["dist"] - math.exp(0.1)) < 1e-6, "the wheel zoomed by %g" % (c2["dist"] / c1["dist"]))
    b.eval("document.getElementById('view-reset').click(); true")
    c3 = b.eval("exodynViewer.camera()")
    check(c3 == c0, "reset gave the camera %s, not %s" % (c3, c0))
    info = b.eval("exodynViewer.info()")
    p = b.eval("(function(){var r=document.getElementById('plot-energy').getBoundingClientRect();"
               "return [r.left, r.top, r.width, r.height];})()")
    b.click(p[0] + 46 + 0.5 * (p[2] - 54), p[1] + 0.5 * p[3])
    now = b.eval("exodynViewer.time()")
    want = 0.5 * (info["t0"] + info["t1"])
    check(abs(now - want) <= 0.01 * (info["t1"] - info["t0"]), "a click mid-plot set t = %g, expected %g" % (now, want))
    # hovering over a rod shows its length and stretch
    S = b.eval("exodynViewer.positions(exodynViewer.time())")
    k = len(S["joint"]) - 1
    mid = [0.5 * (S["joint"][k][a] + S["distal"][k][a]) for a in range(3)]
    q = b.eval("exodynViewer.project(%s)" % json.dumps(mid))
    b.call("Input.dispatchMouseEvent", type="mouseMoved", x=q[0], y=q[1], button="none", buttons=0)
    time.sleep(0.1)
    under = b.eval("exodynViewer.linkAt(%r, %r)" % (q[0], q[1]))
    status = b.eval("document.getElementById('status').textContent")
    want = b.eval("exodynViewer.linkText(%d)" % under) if under >= 0 else "?"
    check(under >= 0 and want in status and ": l = " in want, "hover at a rod: link %s, status %r" % (under, status))
    print("camera: drag, wheel and reset work; plot click -> t = %.4g; hover: %s" % (now, want))


def example(exosim, config, work, fmt):
    os.makedirs(work, exist_ok=True)
    name = os.path.splitext(os.path.basename(config))[0]
    csv_path = os.path.join(work, name + ".csv")
    exosim_run(exosim, config, csv_path)
    head, rows = read_run(csv_path)
    run_file = csv_path
    if fmt != "csv":
        run_file = os.path.join(work, name + "." + fmt)
        exosim_run(exosim, config, run_file)
    html = os.path.join(work, name + ".html")
    _, secs = animate(exosim, run_file, config, html)
    size = static_offline(html)
    if fmt == "csv":  # exosim run --html: the same trajectory data as animate's
        run_html = os.path.join(work, name + "_run.html")
        p, _ = run([exosim, "run", config, "--html", run_html, "--quiet"])
        check(p.returncode == 0 and p.stdout == "", "run --html: exit %d, stdout %d bytes" % (p.returncode, len(p.stdout)))
        a, r = page_data(html), page_data(run_html)
        check(a["t"] == r["t"] and a["pos"] == r["pos"] and a["series"] == r["series"],
              "run --html embeds other data than animate")
    b = browser.Browser(1000, 700)
    try:
        load_s = load(b, html)
        check_clean(b, html)
        n = check_positions(b, head, rows)
        check_screenshot(b, n)
        check_play_and_scrub(b)
        check_camera_and_plot(b)
        for v in ("front", "side", "top", "reset"):
            b.eval("document.getElementById('view-%s').click(); true" % v)
        check_clean(b, html)
    finally:
        b.close()
    print("%s (%s): %d bytes, animate %.2f s, load %.2f s" % (name, fmt, size, secs, load_s))


def large(exosim, config, work):
    os.makedirs(work, exist_ok=True)
    csv_path = os.path.join(work, "large.csv")
    dt = exosim_run(exosim, config, csv_path, "--set", "simulation.t_end=200", "--set", "simulation.dt_out=0.002")
    head, rows = read_run(csv_path)
    check(len(rows) >= 100000, "the large run has %d rows" % len(rows))
    html = os.path.join(work, "large.html")
    p, secs = animate(exosim, csv_path, config, html)
    check("1 in every" in p.stderr and "--max-samples" in p.stderr, "no decimation message: %s" % p.stderr)
    size = static_offline(html)
    check(size < 1500000, "the page of a 100,000-sample run is %d bytes (> 1.5 MB)" % size)
    b = browser.Browser(1000, 700)
    try:
        load_s = load(b, html)
        info = b.eval("exodynViewer.info()")
        check(info["samples"] == len(rows), "info().samples = %s" % info["samples"])
        stride = info["stride"]
        n_kept = len(range(0, len(rows), stride)) + (0 if (len(rows) - 1) % stride == 0 else 1)
        check(info["kept"] == n_kept, "kept %d samples, the rule says %d" % (info["kept"], n_kept))
        check(load_s < 5, "the page took %.2f s to load" % load_s)
        check_clean(b, html)
        check_positions(b, head, rows, stride)
        check_play_and_scrub(b)
    finally:
        b.close()
    print("large: %d rows (run %.1f s), %d bytes, stride %d (%d kept), animate %.2f s, load %.2f s (script %.0f ms)"
          % (len(rows), dt, size, stride, info["kept"], secs, load_s, info["loadMs"]))


def flags(exosim, config, work):
    """A run cut short (its last state marked), and poses below --singular flagged (the
    threshold halfway between the run's smallest and largest |cos psi|)."""
    os.makedirs(work, exist_ok=True)
    csv_path = os.path.join(work, "full.csv")
    exosim_run(exosim, config, csv_path)
    lines = open(csv_path).read().splitlines()
    cut = os.path.join(work, "cut.csv")
    keep = len(lines) // 2
    with open(cut, "w") as f:
        f.write("\n".join(lines[:keep]) + "\n")
    t_last = float(lines[keep - 1].split(",")[0])
    head = lines[0].split(",")
    cps_csv = [min(abs(math.cos(float(l.split(",")[c]))) for c in range(len(head)) if head[c].startswith("psi_"))
               for l in lines[1:keep]]
    thr = 0.5 * (min(cps_csv) + max(cps_csv))  # some poses below, some above
    html = os.path.join(work, "cut.html")
    animate(exosim, cut, config, html, "--singular", repr(thr))
    b = browser.Browser(1000, 700)
    try:
        load(b, html)
        check_clean(b, html)
        info = b.eval("exodynViewer.info()")
        check(info["failed"] and abs(info["t1"] - t_last) < 1e-12, "info() of a run cut at %g: %s" % (t_last, info))
        b.eval("exodynViewer.setTime(%r); true" % t_last)
        status = b.eval("document.getElementById('status').textContent")
        check("the run stopped at t = " in status and "last state" in status, "status at the end: %r" % status)
        # a time with |cos psi| < 0.5 is flagged, one with more is not
        times = [float(l.split(",")[0]) for l in lines[1:keep]]
        cps = b.eval("%s.map(function (t) { return Math.min.apply(null, exodynViewer.positions(t).cos_psi); })"
                     % json.dumps(times))
        low = [t for t, c in zip(times, cps) if c < thr - 0.02]
        high = [t for t, c in zip(times, cps) if c > thr + 0.02]
        check(low and high, "the test run has no pose on each side of |cos psi| = %g" % thr)
        if low and high:
            b.eval("exodynViewer.setTime(%r); true" % low[0])
            s_low = b.eval("document.getElementById('status').textContent")
            b.eval("exodynViewer.setTime(%r); true" % high[0])
            s_high = b.eval("document.getElementById('status').textContent")
            check("near-singular" in s_low and "near-singular" not in s_high,
                  "singular flag: at t=%g %r; at t=%g %r" % (low[0], s_low, high[0], s_high))
        check_clean(b, html)
        # the harness's own control: a page that does request something, and throws, is caught
        bad = os.path.join(work, "control.html")
        with open(bad, "w") as f:
            f.write('<!DOCTYPE html><img src="http://exodyn.invalid/x.png"><script>console.error("x"); '
                    'throw new Error("control")</script>')
        b.navigate("file://" + bad)
        time.sleep(0.2)
        check(any("exodyn.invalid" in u for u in b.requests()), "the network log missed a request: %s" % b.requests())
        check(len(b.console_errors()) >= 2, "the console log missed errors: %s" % b.console_errors())
    finally:
        b.close()
    print("flags: cut at t = %g marked failed; near-singular flagged at %d of %d samples; the harness sees a "
          "control page's request and errors" % (t_last, len(low), len(times)))


def gif_frames(data):
    """The number of images in a GIF (image descriptors after the global colour table)."""
    assert data[:6] in (b"GIF87a", b"GIF89a"), "not a GIF"
    w, h, flags = struct.unpack("<HHB", data[6:11])
    pos = 13 + (3 * 2 ** ((flags & 7) + 1) if flags & 0x80 else 0)
    frames = 0
    while pos < len(data):
        c = data[pos]
        if c == 0x3B:
            break
        if c == 0x21:  # extension: label, then sub-blocks
            pos += 2
            while data[pos]:
                pos += data[pos] + 1
            pos += 1
        elif c == 0x2C:
            frames += 1
            f = data[pos + 9]
            pos += 10 + (3 * 2 ** ((f & 7) + 1) if f & 0x80 else 0)
            pos += 1  # LZW minimum code size
            while data[pos]:
                pos += data[pos] + 1
            pos += 1
        else:
            raise ValueError("bad GIF block 0x%02x at %d" % (c, pos))
    return w, h, frames


def export(exosim, config, work):
    browser.require_chromium()
    if not shutil.which("ffmpeg") and not os.environ.get("EXOSIM_FFMPEG"):
        print("SKIPPED: no ffmpeg on PATH (Debian: apt-get install ffmpeg; bash tools/setup.sh installs it)")
        sys.exit(browser.SKIP)
    os.makedirs(work, exist_ok=True)
    csv_path = os.path.join(work, "run.csv")
    exosim_run(exosim, config, csv_path)
    head, rows = read_run(csv_path)
    gif = os.path.join(work, "run.gif")
    if os.path.exists(gif):
        os.remove(gif)
    p, secs = animate(exosim, csv_path, config, gif, "--size", "240x180", "--fps", "5", "--quiet")
    data = open(gif, "rb").read()
    w, h, frames = gif_frames(data)
    want = int(math.floor((rows[-1][0] - rows[0][0]) * 5 + 1e-9)) + 1
    check((w, h) == (240, 180), "GIF of %dx%d" % (w, h))
    check(frames == want, "GIF of %d frames, expected %d" % (frames, want))
    print("gif: %d frames %dx%d, %d bytes, %.2f s" % (frames, w, h, len(data), secs))
    mp4 = os.path.join(work, "run.mp4")
    p, secs = animate(exosim, csv_path, config, mp4, "--size", "240x180", "--fps", "5", "--quiet")
    data = open(mp4, "rb").read()
    check(data[4:8] == b"ftyp", "the MP4 has no ftyp box")
    print("mp4: %d bytes, %.2f s" % (len(data), secs))
    png = os.path.join(work, "frame.png")
    p, secs = animate(exosim, csv_path, config, png, "--size", "320x240", "--at", "0,%r" % rows[-1][0],
                      "--view", "side")
    outs = [os.path.join(work, "frame_%d.png" % k) for k in (1, 2)]
    imgs = []
    for o in outs:
        if check(os.path.exists(o), "no %s" % o):
            w, h, px = browser.decode_png(open(o, "rb").read())
            check((w, h) == (320, 240), "%s is %dx%d" % (o, w, h))
            imgs.append(px)
    if len(imgs) == 2:
        check(imgs[0] != imgs[1], "the frames at two times are the same picture")
    print("png: 2 frames, %.2f s" % secs)
    interrupted_export(exosim, csv_path, config, work)


def interrupted_export(exosim, csv_path, config, work):
    """A SIGINT while Chromium draws: exit 130 with the message, the browser stopped, the
    temporary directory (frames, Chromium's profile) removed, the old output intact."""
    tmp = os.path.join(work, "tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    gif = os.path.join(work, "kept.gif")
    with open(gif, "wb") as f:
        f.write(b"old output")
    env = dict(os.environ, TMPDIR=tmp)
    p = subprocess.Popen([exosim, "animate", csv_path, "--config", config, "-o", gif, "--size", "240x180",
                          "--fps", "5", "--quiet"], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and p.poll() is None:  # the browser's profile: it is drawing
        if any(os.path.isdir(os.path.join(tmp, d, "profile")) for d in os.listdir(tmp)):
            break
        time.sleep(0.02)
    time.sleep(0.3)
    sent = p.poll() is None
    if sent:
        p.send_signal(2)
    try:
        out, err = p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        check(False, "interrupted export: exosim still running 30 s after SIGINT")
    if not check(sent, "interrupted export: exosim finished before the SIGINT (exit %d): %s" % (p.returncode, err)):
        return
    check(p.returncode == 130, "interrupted export: exit %d, expected 130; stderr: %s" % (p.returncode, err))
    check("interrupted by SIGINT" in err, "interrupted export: no message; stderr: %s" % err)
    check(out == "", "interrupted export: stdout %r" % out)
    check(os.listdir(tmp) == [], "interrupted export: left in TMPDIR: %s" % os.listdir(tmp))
    check(open(gif, "rb").read() == b"old output", "interrupted export: the old output changed")
    print("interrupted export: exit 130, TMPDIR empty, old output kept")


def main():
    what, exosim, config, work = sys.argv[1:5]
    if what == "example":
        fmt = sys.argv[6] if len(sys.argv) > 6 and sys.argv[5] == "--format" else "csv"
        browser.require_chromium()
        example(exosim, config, work, fmt)
    elif what == "large":
        browser.require_chromium()
        large(exosim, config, work)
    elif what == "flags":
        browser.require_chromium()
        flags(exosim, config, work)
    elif what == "export":
        export(exosim, config, work)
    else:
        sys.exit("unknown check " + what)
    browser.finish()


if __name__ == "__main__":
    main()
