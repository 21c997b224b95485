#!/usr/bin/env python3
"""The README's rehearsal of a calibration captured by the robot (issue 20), on loopback: for each
cell (a camera standing in front of a UR10e at a different place, the iPad on the flange), the
three commands with no file written by hand --

  lightpaint calibrate poses --camera camera.json --fixed ROUGH --mount ROUGH --count 20 --arm ur10e
  lightpaint calibrate capture --robot 127.0.0.1 --arm ur10e --poses poses.json
      --camera-source virtual:truth.json --out run
  lightpaint calibrate hand-eye --samples run/samples.json --camera camera.json

-- against the simulated controller (lightpaint sim-robot) and the studio's virtual camera (the
cell's truth from lightpaint calibrate studio --fixed --mount; its photographs have the studio's
blur and noise, the robot's true pose off the reported one by UR's repeatability). The errors of
T_ee_display and T_base_camera against the truth, beside the calibration bench's medians at
n = 20 poses and 0.3 px (lightpaint calibrate bench --scenes 50 --poses 20 --noise-px 0.3).

Usage: scripts/capture_figures.py build/lightpaint [--out out/capture_figures.json]
"""
import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

# (the camera's pose in the base: mm and rotation vector; a rough guess of it, as a user measures)
# Each camera looks at (600, 0, 650) mm, the image's rows level.
CELLS = [
    ("1500,0,700,-1.0142,-1.0142,1.3217", "1480,20,690,-1.0,-1.0,1.3"),
    ("1300,500,600,-0.8202,-1.5939,1.6892", "1320,480,610,-0.81,-1.58,1.68"),
    ("1400,-600,800,-1.5818,-0.7909,0.6811", "1380,-590,790,-1.57,-0.78,0.69"),
]
MOUNT, MOUNT_ROUGH = "0,0,30,3.14159,0,0", "0,0,40,3.14,0,0"


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s: %s" % (" ".join(cmd), p.stderr.strip()))
    return p.stdout


def error(a, b):
    A, B = np.array(a).reshape(4, 4), np.array(b).reshape(4, 4)
    R = A[:3, :3].T @ B[:3, :3]
    angle = math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(R) - 1) / 2))))
    return angle, 1000 * np.linalg.norm(A[:3, 3] - B[:3, 3])


def one(lp, work, i, fixed, rough):
    d = os.path.join(work, "cell%d" % i)
    st = os.path.join(d, "studio")
    run([lp, "calibrate", "studio", "--setup", "display-on-robot", "--fixed", fixed, "--mount",
         MOUNT, "--no-images", "--poses", "3", "--out", st])
    poses = os.path.join(d, "poses.json")
    run([lp, "calibrate", "poses", "--camera", os.path.join(st, "camera.json"), "--fixed", rough,
         "--mount", MOUNT_ROUGH, "--count", "20", "--near-mm", "500", "--far-mm", "900", "--arm",
         "ur10e", "--out", poses])
    sim = subprocess.Popen([lp, "sim-robot", "--robot", "ur10e", "--rtde-port", "0",
                            "--script-port", "0", "--dashboard-port", "0", "--quiet",
                            "--duration", "600"], stdout=subprocess.PIPE, text=True)
    try:
        ports = json.loads(sim.stdout.readline())
        cap = json.loads(run([lp, "calibrate", "capture", "--robot", "127.0.0.1", "--arm", "ur10e",
                              "--rtde-port", str(ports["rtde_port"]), "--script-port",
                              str(ports["script_port"]), "--dashboard-port",
                              str(ports["dashboard_port"]), "--poses", poses, "--camera-source",
                              "virtual:" + os.path.join(st, "truth.json"), "--out",
                              os.path.join(d, "run"), "--json"]))
    finally:
        sim.terminate()
        sim.wait()
    he = os.path.join(d, "run", "handeye.json")
    run([lp, "calibrate", "hand-eye", "--samples", os.path.join(d, "run", "samples.json"),
         "--camera", os.path.join(st, "camera.json"), "--out", he])
    h, t = json.load(open(he)), json.load(open(os.path.join(st, "truth.json")))
    m, c = error(h["T_ee_display"], t["T_ee_display"]), error(h["T_base_camera"], t["T_base_camera"])
    return {"camera_mm_rad": fixed, "captured": cap["captured"], "skipped": len(cap["skipped"]),
            "capture_s": cap["seconds"], "rms_px": h["rms_px"],
            "mount_deg": m[0], "mount_mm": m[1], "camera_deg": c[0], "camera_mm": c[1]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("lightpaint")
    ap.add_argument("--out", default="out/capture_figures.json")
    a = ap.parse_args()
    lp = os.path.abspath(a.lightpaint)
    with tempfile.TemporaryDirectory() as work:
        with concurrent.futures.ThreadPoolExecutor(max_workers=3) as pool:
            rows = list(pool.map(lambda c: one(lp, work, c[0], *c[1]), enumerate(CELLS)))
    bench = json.loads(run([lp, "calibrate", "bench", "--scenes", "50", "--poses", "20",
                            "--noise-px", "0.3", "--json"]))
    b = next(r for r in bench["methods"] if r["method"] == "bundle")
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump({"runs": rows, "bench_bundle": b}, f, indent=2)
    print("| camera (mm, rad) | poses captured (skipped) | capture | RMS | T_ee_display error | "
          "T_base_camera error |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %d (%d) | %.0f s | %.3f px | %.3f° / %.2f mm | %.3f° / %.2f mm |" % (
            r["camera_mm_rad"], r["captured"], r["skipped"], r["capture_s"], r["rms_px"],
            r["mount_deg"], r["mount_mm"], r["camera_deg"], r["camera_mm"]))
    print("| calibrate bench, bundle, medians of 50 scenes (n = 20, 0.3 px) | | | | "
          "%.3f° / %.2f mm | %.3f° / %.2f mm |" % (
              b["mounted_rotation_deg"], b["mounted_translation_mm"], b["fixed_rotation_deg"],
              b["fixed_translation_mm"]))


if __name__ == "__main__":
    sys.exit(main())
