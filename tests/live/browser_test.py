#!/usr/bin/python3
"""The live display as a user sees it: lightpaint sim-robot runs the program of a plan, lightpaint
live streams to the browser page, and a real headless Chromium (Selenium, chromedriver) shows it.

  browser_test.py LIGHTPAINT DATA_DIR WORK_DIR CASE

CASE is one of:
  shoot    screenshots while lit match `lightpaint frames` for the station the frame log says was
           shown (overlap of lit pixels >= 0.9); latency and bandwidth figures are printed
  access   a missing or wrong token is refused (401/403), a second display is refused (409),
           the page is not served beyond loopback
  window   the native window under Xvfb: no refresh missed, the screen matches `frames`
  faults   the RTDE stream cut mid-sweep: black within a frame, lit again after the reconnect;
           a protective stop: black
Exit status 0 when every check passes; each failed check is printed.
"""
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request

import numpy as np

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def run(args, **kw):
    r = subprocess.run(args, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        print(" ".join(args), "\n", r.stdout[-2000:], r.stderr[-4000:], file=sys.stderr)
    return r


def start_json_process(args):
    """Starts a process whose first stdout line is a JSON object; returns (process, object)."""
    p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = p.stdout.readline()
    if not line:
        print(p.stderr.read(), file=sys.stderr)
        raise SystemExit("no first line from " + " ".join(args))
    return p, json.loads(line)


def browser(width, height):
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    o = Options()
    for a in ["--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
              "--force-device-scale-factor=1", "--window-size=%d,%d" % (width, height),
              "--disable-background-timer-throttling", "--disable-renderer-backgrounding"]:
        o.add_argument(a)
    d = webdriver.Chrome(service=Service(shutil.which("chromedriver") or "/usr/bin/chromedriver"),
                         options=o)
    # The display's own pixels, one CSS pixel each (an iPad is 2732 x 2048 at devicePixelRatio 2;
    # here 1, so the page's canvas is the frame's size).
    d.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                      {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})
    return d


def png_gray(path):
    import cv2
    img = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    if img is None:
        raise SystemExit("cannot read " + path)
    return img


def overlap(a, b, threshold=48):
    """Lit pixels of a (> threshold of 255) that are within one pixel of a lit pixel of b, and the
    other way round: the smaller of the two fractions (1: the same lines)."""
    import cv2
    la, lb = a > threshold, b > threshold
    if la.sum() == 0 or lb.sum() == 0:
        return 0.0, int(la.sum()), int(lb.sum())
    k = np.ones((3, 3), np.uint8)
    da = cv2.dilate(la.astype(np.uint8), k) > 0
    db = cv2.dilate(lb.astype(np.uint8), k) > 0
    return min((la & db).sum() / la.sum(), (lb & da).sum() / lb.sum()), int(la.sum()), int(lb.sum())


def read_frame_log(path):
    import csv
    with open(path) as f:
        return {int(r["sequence"]): r for r in csv.DictReader(f)}


def make_plan(lp, data, work):
    plan = os.path.join(work, "plan.json")
    script = os.path.join(work, "sweep.script")
    # 240 stations a second: the station nearest to any pose is within a few hundredths of a mm,
    # so the frame of the station the robot was at is the frame the page should show.
    r = run([lp, "plan", os.path.join(data, "triceratops.off"), "--size", "120", "--exposure", "6",
             "--fps", "240", "--out", plan])
    check(r.returncode == 0, "plan the triceratops")
    r = run([lp, "program", plan, "--robot", "ur10e", "--mount", "0,0,40,3.14159265,0,0",
             "--exposure", "6", "--max-joint-accel", "40", "--out", script])
    check(r.returncode == 0, "program the sweep")
    return plan, script


def case_shoot(lp, data, work):
    """lightpaint shoot as a user runs it: the page in Chromium, the program on sim-robot."""
    plan, script = make_plan(lp, data, work)
    sim, ports = start_json_process([lp, "sim-robot", "--robot", "ur10e", "--rtde-port", "0",
                                     "--script-port", "0", "--dashboard-port", "0", "--quiet",
                                     "--duration", "300"])
    shot_dir = os.path.join(work, "shot")
    shoot, urls = start_json_process([lp, "shoot", plan, script, "--robot", "127.0.0.1",
                                      "--rtde-port", str(ports["rtde_port"]), "--script-port",
                                      str(ports["script_port"]), "--dashboard-port",
                                      str(ports["dashboard_port"]), "--web-port", "0", "--json",
                                      "--out", shot_dir, "--wait-display", "60",
                                      "--image-size", "960x540"])
    log = os.path.join(shot_dir, "frames.csv")
    check(urls["display_url"].startswith("http://127.0.0.1:"), "the page is served on loopback")
    spec = json.load(open(plan))["display"]
    width, height = spec["width_px"], spec["height_px"]
    d = browser(width, height)
    shots = []
    try:
        d.get(urls["display_url"])
        time.sleep(0.5)
        check(d.execute_script("return window.lp.armed") is False, "not armed before the tap")
        d.find_element("tag name", "body").click()
        deadline = time.time() + 20
        while time.time() < deadline and not d.execute_script(
                "return window.lp.connected && window.lp.armed"):
            time.sleep(0.1)
        check(d.execute_script("return window.lp.armed"), "armed by the tap")
        size = d.execute_script("return [document.getElementById('c').width, "
                                "document.getElementById('c').height]")
        check(size == [width, height], "the canvas is the display's size: %s" % size)
        # The shoot sends the program once the page is armed. Screenshots through the sweep,
        # each of one known frame (the page holds it).
        while shoot.poll() is None:
            time.sleep(0.2)
            d.execute_script("window.lp.hold = true")
            time.sleep(0.06)  # the animation frame in progress finishes
            seq = d.execute_script("return window.lp.shown")
            path = os.path.join(work, "shot_%d.png" % len(shots))
            d.save_screenshot(path)
            if d.execute_script("return window.lp.shown") == seq:
                shots.append((seq, path))
            d.execute_script("window.lp.hold = false")
        page = d.execute_script("return window.lp")
    finally:
        d.quit()
    out, err = shoot.communicate(timeout=120)
    sim.send_signal(signal.SIGTERM)
    sim.wait(timeout=30)
    if shoot.returncode != 0:
        print(err, file=sys.stderr)
    check(shoot.returncode == 0, "the shoot finished (status %d)" % shoot.returncode)
    result = json.loads(out.strip().splitlines()[-1])
    summary = result["live"]
    print(json.dumps({k: summary[k] for k in ("lit", "dark", "presented", "late", "stale_lit")}))
    print("pose-to-photon ms:", json.dumps(summary["photon_ms"]))
    print("pose-to-ready ms:", json.dumps(summary["ready_ms"]))
    print("bytes per lit frame:", json.dumps(summary["bytes_per_lit_frame"]))
    print("page:", json.dumps(page))
    check(result["end"] == "finished", "the shoot ended with the program: %s" % result["end"])
    check(summary["lit"] > 1000, "lit frames: %d" % summary["lit"])
    check(summary["stale_lit"] == 0, "no lit frame from a stale pose")
    check(summary["presented"] > 200, "frames presented: %d" % summary["presented"])
    # The photo of what the page showed (preview --frame-log, written by the shoot): the lit
    # frames the page reported presenting. Screenshots stall the page's drawing (each takes a few
    # hundred ms), so this one is sparse; case_photo is the shoot without them.
    pv = result["preview"]
    print("photo of what was shown: %d frames, %.3f mm displacement, coverage %.3f, IoU %.3f"
          % (pv["frames"], pv["mean_displacement_mm"], pv["coverage"], pv["silhouette_iou"]))
    lit_presented = sum(1 for r in read_frame_log(log).values()
                        if r["state"] == "lit" and r["presented_s"] != "nan")
    check(pv["shown"]["lit_frames_shown"] == pv["frames"] and
          0.9 * lit_presented <= pv["frames"] <= lit_presented,
          "the photo is of the lit frames the page presented: %d of %d"
          % (pv["frames"], lit_presented))
    check(os.path.exists(os.path.join(shot_dir, "shown.png")), "the photo written")

    frames = read_frame_log(log)
    # Where the display truly was when each lit frame was lit (the robot's own pose log, on the
    # controller's clock): the prediction's error, and what it would be without prediction.
    poses = np.loadtxt(os.path.join(shot_dir, "poses.csv"), delimiter=",", skiprows=1)
    # The pose log's clock starts at its first sample: find its offset to the controller's from
    # the measured poses the frame log recorded (the same samples).
    lit_rows = [r for r in frames.values() if r["state"] == "lit"]
    offsets = []
    for row in lit_rows[:: max(1, len(lit_rows) // 50)]:
        m = np.array([float(row[c]) for c in ("mx_mm", "my_mm", "mz_mm")])
        i = int(np.argmin(np.linalg.norm(poses[:, 1:4] - m, axis=1)))
        offsets.append(float(row["pose_t_s"]) - poses[i, 0])
    poses[:, 0] += np.median(offsets)
    err_pred, err_meas = [], []
    for row in frames.values():
        if row["state"] != "lit" or row["presented_s"] == "nan":
            continue
        t = float(row["presented_s"]) - (float(row["measured_s"]) - float(row["pose_t_s"]))
        if not poses[0, 0] <= t <= poses[-1, 0]:
            continue
        true = np.array([np.interp(t, poses[:, 0], poses[:, c]) for c in (1, 2, 3)])
        pred = np.array([float(row[c]) for c in ("x_mm", "y_mm", "z_mm")])
        meas = np.array([float(row[c]) for c in ("mx_mm", "my_mm", "mz_mm")])
        err_pred.append(np.linalg.norm(pred - true))
        err_meas.append(np.linalg.norm(meas - true))
    check(len(err_pred) > 50, "lit presented frames with the true pose: %d" % len(err_pred))
    print("display displaced from where it was when lit: %.3f mm mean with prediction, "
          "%.3f mm without" % (np.mean(err_pred), np.mean(err_meas)))
    check(np.mean(err_pred) < 0.5 * np.mean(err_meas), "prediction halves the displacement at least")
    stations = json.load(open(plan))["stations"]
    s_mm = np.array([s["s_mm"] for s in stations])
    compared = 0
    for seq, path in shots:
        row = frames.get(seq)
        if row is None or row["state"] != "lit":
            continue
        k = int(np.argmin(np.abs(s_mm - float(row["s_predicted_mm"]))))
        ref_dir = os.path.join(work, "ref_%d" % seq)
        r = run([lp, "frames", plan, "--stations", "%d:%d" % (k, k), "--out", ref_dir])
        if r.returncode != 0:
            check(False, "frames --stations %d" % k)
            continue
        shot = png_gray(path)[:height, :width]
        ref = png_gray(os.path.join(ref_dir, "frame_00001.png"))
        if (ref > 48).sum() < 200:
            # A plane that grazes the model's tip: a few pixels, which 0.01 mm changes entirely.
            print("skip frame %s: station %d's frame has %d lit px" % (seq, k, (ref > 48).sum()))
            continue
        o, na, nb = overlap(shot, ref)
        compared += 1
        check(o >= 0.9, "frame %d (station %d, %.2f mm from it): overlap %.3f of %d / %d lit px"
              % (seq, k, abs(s_mm[k] - float(row["s_predicted_mm"])), o, na, nb))
    # A screenshot at 2732 x 2048 takes a few hundred ms on a loaded machine: at least three
    # land in the 6 s lit part.
    check(compared >= 3, "lit screenshots compared: %d" % compared)


def case_photo(lp, data, work):
    """A shoot with the page in Chromium left alone (no screenshots): the photo of what it
    showed is the plan's photo, a frame a refresh, the light where it belongs."""
    plan, script = make_plan(lp, data, work)
    sim, ports = start_json_process([lp, "sim-robot", "--robot", "ur10e", "--rtde-port", "0",
                                     "--script-port", "0", "--dashboard-port", "0", "--quiet",
                                     "--duration", "300"])
    shot_dir = os.path.join(work, "shot")
    shoot, urls = start_json_process([lp, "shoot", plan, script, "--robot", "127.0.0.1",
                                      "--rtde-port", str(ports["rtde_port"]), "--script-port",
                                      str(ports["script_port"]), "--dashboard-port",
                                      str(ports["dashboard_port"]), "--web-port", "0", "--json",
                                      "--out", shot_dir, "--wait-display", "60",
                                      "--image-size", "960x540"])
    spec = json.load(open(plan))["display"]
    d = browser(spec["width_px"], spec["height_px"])
    try:
        d.get(urls["display_url"])
        d.find_element("tag name", "body").click()
        out, err = shoot.communicate(timeout=120)
    finally:
        d.quit()
    sim.send_signal(signal.SIGTERM)
    sim.wait(timeout=30)
    if shoot.returncode != 0:
        print(err, file=sys.stderr)
    check(shoot.returncode == 0, "the shoot finished (status %d)" % shoot.returncode)
    result = json.loads(out.strip().splitlines()[-1])
    pv = result["preview"]
    print("photo of what was shown: %d frames, %.3f mm displacement, coverage %.3f, IoU %.3f"
          % (pv["frames"], pv["mean_displacement_mm"], pv["coverage"], pv["silhouette_iou"]))
    r = run([lp, "preview", plan, "--mode", "contour", "--image-size", "960x540", "--json",
             "--out", os.path.join(work, "planned.png")])
    check(r.returncode == 0, "the plan's own photo")
    planned = json.loads(r.stdout)
    print("the plan's photo: %d frames, coverage %.3f, IoU %.3f"
          % (planned["frames"], planned["coverage"], planned["silhouette_iou"]))
    # A frame a refresh at 60 Hz (the plan has 240 stations a second); a loaded machine's
    # headless Chromium misses a few.
    check(0.9 * 6 * 60 <= pv["frames"] <= 6 * 60 + 6, "a frame a refresh through the 6 s: %d"
          % pv["frames"])
    check(abs(pv["exposure_s"] - planned["exposure_s"]) < 0.2, "lit for the plan's 6 s: %.2f s"
          % pv["exposure_s"])
    check(pv["mean_displacement_mm"] < 0.1, "the light where it belongs: %.3f mm"
          % pv["mean_displacement_mm"])
    # The plan's own photo has 240 frames a second, the page 60: its 0.3 mm line every 0.33 mm
    # leaves slivers the plan's 0.08 mm spacing does not (0.984 against 1.000 here, alone).
    check(pv["coverage"] > planned["coverage"] - 0.05 and
          pv["silhouette_iou"] > planned["silhouette_iou"] - 0.02,
          "the plan's photo, as shown: coverage %.3f (plan %.3f), IoU %.3f (plan %.3f)"
          % (pv["coverage"], planned["coverage"], pv["silhouette_iou"], planned["silhouette_iou"]))


def case_faults(lp, data, work):
    """The stream cut mid-sweep (black within a frame, lit again after the reconnect), and a
    protective stop (black, and it stays black), on the simulated display."""
    plan = os.path.join(work, "plan.json")
    script = os.path.join(work, "sweep.script")
    # The faults 3 s into the 8 s lit part (sim-robot --faults-after-lit).
    check(run([lp, "plan", os.path.join(data, "triceratops.off"), "--size", "120", "--exposure",
               "8", "--out", plan]).returncode == 0, "plan")
    check(run([lp, "program", plan, "--robot", "ur10e", "--mount", "0,0,40,3.14159265,0,0",
               "--exposure", "8", "--max-joint-accel", "40", "--out", script]).returncode == 0,
          "program")
    for fault in ("--close-rtde-at", "--stall-rtde-at", "--protective-stop-at"):
        sim, ports = start_json_process([lp, "sim-robot", "--robot", "ur10e", "--rtde-port", "0",
                                         "--script-port", "0", "--dashboard-port", "0",
                                         "--quiet", "--duration", "120", "--faults-after-lit",
                                         fault, "3"])
        log = os.path.join(work, "frames%s.csv" % fault)
        live = subprocess.Popen([lp, "live", plan, "--robot", "127.0.0.1", "--rtde-port",
                                 str(ports["rtde_port"]), "--display", "none", "--log", log,
                                 "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True)
        robot = subprocess.run([lp, "robot", "run", script, "--robot", "127.0.0.1", "--rtde-port",
                                str(ports["rtde_port"]), "--script-port", str(ports["script_port"]),
                                "--dashboard-port", str(ports["dashboard_port"]), "--timeout",
                                "30"], capture_output=True, text=True)
        time.sleep(1)
        live.send_signal(signal.SIGINT)
        out, err = live.communicate(timeout=60)
        sim.send_signal(signal.SIGTERM)
        sim.wait(timeout=30)
        check(live.returncode == 0, "live %s: ends cleanly" % fault)
        summary = json.loads(out.strip().splitlines()[-1])
        check(summary["stale_lit"] == 0, "live %s: no lit frame from a stale pose" % fault)
        # This machine (a virtual one, in CI) stops every thread now and then for up to 20-30 ms
        # whatever its priority; the loop counts the waits it woke late from. A silence or a
        # late blank is the loop's fault only when it was not held up.
        held_up = summary["late_wakes"] > 0
        print("live %s: loop held up %d times, at most %.1f ms (real-time priority: %s)" %
              (fault, summary["late_wakes"], summary["max_late_wake_ms"],
               summary["realtime_priority"]))
        limit_ms = 1000 / 60 + (summary["max_late_wake_ms"] if held_up else 0)
        rows = list(read_frame_log(log).values())
        states = [r["state"] for r in rows]
        runs = [states[0]] + [b for a, b in zip(states, states[1:]) if a != b] if states else []
        print("live %s: states in order: %s" % (fault, " ".join(runs[:12])))
        # Every pose that arrived more than one display frame after the one before it: the
        # display went dark within a frame of the last one (unless it already was).
        lit_idx = [i for i, s in enumerate(states) if s == "lit"]
        check(len(lit_idx) > 500, "live %s: lit frames %d" % (fault, len(lit_idx)))
        if not lit_idx:
            continue
        gaps = 0
        for i in range(1, len(rows)):
            prev, cur = rows[i - 1], rows[i]
            silence = float(cur["arrival_s"]) - float(prev["arrival_s"])
            if prev["state"] == "lit" and cur["state"] == "lit" and silence > limit_ms / 1000:
                check(False, "%s: lit across a %.1f ms silence at pose %s" %
                      (fault, silence * 1e3, prev["pose_t_s"]))
            if prev["state"] == "lit" and cur["state"] == "stale":
                gaps += 1
                dark_ms = (float(cur["ready_s"]) - float(prev["arrival_s"])) * 1e3
                check(dark_ms < limit_ms, "%s: dark %.1f ms after the last pose (limit %.1f)" %
                      (fault, dark_ms, limit_ms))
        if fault == "--stall-rtde-at":
            check(gaps >= 1, "stall: the display went dark")
            stall_end = next(i for i in range(len(rows)) if states[i] == "stale")
            check("lit" in states[stall_end:], "stall: lit again when the stream came back")
        if fault == "--protective-stop-at":
            stop = next((i for i in range(lit_idx[0], len(rows)) if states[i] == "not_running"), None)
            check(stop is not None, "protective stop: dark because the arm stopped")
            if stop is not None:
                check("lit" not in states[stop:], "protective stop: never lit again")
                dark_ms = (float(rows[stop]["ready_s"]) - float(rows[stop]["arrival_s"])) * 1e3
                check(dark_ms < limit_ms, "protective stop: dark %.1f ms after its pose" % dark_ms)
        if fault == "--close-rtde-at":
            # On loopback the client is back within milliseconds: lit to the end of the sweep.
            check(float(rows[lit_idx[-1]]["pose_t_s"]) - float(rows[lit_idx[0]]["pose_t_s"]) > 7.5,
                  "cut: lit again after the reconnect, to the end of the 8 s lit part")


def read_xwd_gray(path):
    """The X screen dumped by xwd (ZPixmap, 32 bits per pixel) as 8-bit gray (the green channel:
    the frames here are white)."""
    import struct
    d = open(path, "rb").read()
    h = struct.unpack(">25I", d[:100])
    header, fmt, width, height, order, bpp, stride, ncolors = h[0], h[2], h[4], h[5], h[7], h[11], h[12], h[19]
    if fmt != 2 or bpp != 32:
        raise SystemExit("unexpected xwd format %d, %d bits per pixel" % (fmt, bpp))
    px = np.frombuffer(d, np.uint8, count=stride * height, offset=header + 12 * ncolors)
    px = px.reshape(height, stride)[:, : 4 * width].reshape(height, width, 4)
    return px[:, :, 1].copy()


def case_window(lp, data, work):
    """The native window under Xvfb: every refresh presented, and the screen (xwd) matches
    `lightpaint frames` for the station the frame log says was on it."""
    plan = os.path.join(work, "plan.json")
    # Slow (0.5 mm/s) so that the frames shown while xwd reads the screen are the same to a
    # hundredth of a millimetre; a short run-up so that it is lit soon.
    check(run([lp, "plan", os.path.join(data, "triceratops.off"), "--size", "120", "--speed", "0.5",
               "--run-up", "1", "--out", plan]).returncode == 0, "plan")
    spec = json.load(open(plan))["display"]
    width, height = spec["width_px"], spec["height_px"]
    display = ":%d" % (90 + os.getpid() % 9)
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "%dx%dx24" % (width, height),
                             "-nolisten", "tcp"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.5)
    env = dict(os.environ, DISPLAY=display)
    log = os.path.join(work, "frames.csv")
    shots = []
    try:
        # First undisturbed (xwd stalls the X server while it reads the screen): the refreshes.
        # This virtual machine stops every thread now and then for 10-30 ms (docs/live.md), which
        # no program can present through: a run with a miss is run once more, and that one
        # must miss none.
        for attempt in range(2):
            r = run([lp, "live", plan, "--clock", "--display", "window", "--duration", "10",
                     "--json"], env=env)
            check(r.returncode == 0, "live on the window ends cleanly")
            summary = json.loads(r.stdout.strip().splitlines()[-1])
            w = summary["window"]
            print("window:", json.dumps(w))
            print("pose-to-photon ms:", json.dumps(summary["photon_ms"]))
            if w["missed_refreshes"] == 0:
                break
        check(w["width_px"] == width and w["height_px"] == height, "the window fills the screen")
        check(w["presents"] > 0.95 * 10 * w["refresh_hz"], "presents: %d in 10 s" % w["presents"])
        check(w["missed_refreshes"] == 0, "no refresh missed at %.0f Hz: %d missed" %
              (w["refresh_hz"], w["missed_refreshes"]))
        # Then the screen itself.
        live = subprocess.Popen([lp, "live", plan, "--clock", "--display", "window", "--duration",
                                 "12", "--log", log, "--json"], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, env=env)
        # Wait until it says lit (the run-up and the start take longer on a loaded machine).
        import select
        deadline = time.time() + 60
        while time.time() < deadline:
            ready, _, _ = select.select([live.stderr], [], [], 1)
            if ready and "LIT" in live.stderr.readline():
                break
        time.sleep(0.5)
        for k in range(3):
            path = os.path.join(work, "screen_%d.xwd" % k)
            t0 = time.monotonic()  # the clock lightpaint's logs use (steady_clock)
            subprocess.run(["xwd", "-root", "-silent", "-out", path], env=env, check=True)
            shots.append((t0, path))
            time.sleep(2)
        out, err = live.communicate(timeout=60)
        check(live.returncode == 0, "live on the window ends cleanly: " + err[-300:])
    finally:
        xvfb.terminate()
        xvfb.wait(timeout=10)
    rows = sorted((r for r in read_frame_log(log).values() if r["presented_s"] != "nan"),
                  key=lambda r: float(r["presented_s"]))
    stations = json.load(open(plan))["stations"]
    s_mm = np.array([s["s_mm"] for s in stations])
    for t0, path in shots:
        before = [r for r in rows if float(r["presented_s"]) <= t0]
        if not before or before[-1]["state"] != "lit":
            check(False, "a lit frame on the screen at %.3f" % t0)
            continue
        row = before[-1]
        k = int(np.argmin(np.abs(s_mm - float(row["s_predicted_mm"]))))
        ref_dir = os.path.join(work, "ref_%s" % row["sequence"])
        if run([lp, "frames", plan, "--stations", "%d:%d" % (k, k), "--out", ref_dir]).returncode:
            check(False, "frames --stations %d" % k)
            continue
        o, na, nb = overlap(read_xwd_gray(path), png_gray(os.path.join(ref_dir, "frame_00001.png")))
        check(o >= 0.9, "screen with frame %s (station %d): overlap %.3f of %d / %d lit px"
              % (row["sequence"], k, o, na, nb))


def http_status(url):
    try:
        with urllib.request.urlopen(url, timeout=5) as r:
            return r.status
    except urllib.error.HTTPError as e:
        return e.code


def case_access(lp, data, work):
    plan, _ = make_plan(lp, data, work)
    live, urls = start_json_process([lp, "live", plan, "--clock", "--web-port", "0", "--json",
                                     "--wait-display", "0", "--duration", "30"])
    try:
        url = urls["display_url"]
        base = url.split("?")[0]
        check(http_status(url) == 200, "the page with its token: 200")
        check(http_status(base) == 401, "no token: 401")
        check(http_status(base + "?token=0123") == 403, "a wrong token: 403")
        check(http_status(urls["operator_url"]) == 200, "the operator page with its token: 200")
        op_base = urls["operator_url"].split("?")[0]
        check(http_status(op_base + "?token=" + url.split("token=")[1]) == 403,
              "the display's token does not open the operator page")
        # Not reachable on this machine's other addresses (bound to 127.0.0.1).
        others = set()
        try:
            out = subprocess.run(["hostname", "-I"], capture_output=True, text=True).stdout
            others = {a for a in out.split() if "." in a and not a.startswith("127.")}
        except OSError:
            pass
        print("this machine's other addresses:", sorted(others))
        for ip in others:
            s = socket.socket()
            s.settimeout(2)
            refused = s.connect_ex((ip, urls["web_port"])) != 0
            s.close()
            check(refused, "not reachable on %s" % ip)
        d1 = browser(800, 600)
        d2 = browser(800, 600)
        try:
            d1.get(url)
            deadline = time.time() + 10
            while time.time() < deadline and not d1.execute_script("return window.lp.connected"):
                time.sleep(0.1)
            check(d1.execute_script("return window.lp.connected"), "the first display connects")
            d2.get(url)
            time.sleep(2)
            check(not d2.execute_script("return window.lp.connected"),
                  "a second display is refused")
            check(d1.execute_script("return window.lp.connected"), "the first one stays")
            # The operator page: the loop's figures and the current frame's thumbnail.
            d2.get(urls["operator_url"])
            time.sleep(2.5)
            text = d2.find_element("id", "t").text
            check("pose source" in text and "the plan's clock" in text and "frames" in text
                  and ("state lit" in text or "state dark" in text),
                  "the operator page shows the loop's figures: %r" % text[:200])
            cap = d2.find_element("id", "cap").text
            check(cap.startswith("frame "), "the operator page draws the current frame: %r" % cap)
        finally:
            d1.quit()
            d2.quit()
    finally:
        live.send_signal(signal.SIGINT)
        live.communicate(timeout=60)


def main():
    if len(sys.argv) != 5:
        raise SystemExit(__doc__)
    lp, data, work, case = sys.argv[1:]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    {"shoot": case_shoot, "photo": case_photo, "access": case_access, "faults": case_faults,
     "window": case_window}[case](lp, data, work)
    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
