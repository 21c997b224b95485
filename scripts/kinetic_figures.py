#!/usr/bin/env python3
"""The README's table of kinetic photography (issue 18): every bundled model and five of CGAL's
data set (Debian's libcgal-dev data.tar.gz), each at 1000 mm planned for the 50" TV for kinetic
photography (lightpaint plan --display tv-50 --size 1000 --exposure 30 --kinetic), then
`lightpaint kinetic` on a UR10 with the TV standing 2.4 m in front of the arm, its centre 1 m up,
facing it (no viewpoint given): the viewpoint it chose, the camera's path length and speed, the
smallest field-of-view margin and distance to the screen; then the photo of the kinetic file
(lightpaint preview kinetic.json: the camera at the virtual viewpoint, slab mode) and, beside it,
the light painting of the same plan from the same camera (lightpaint preview plan.json
--camera-pose VIRTUAL, the same lens). And, for each model, whether `kinetic` finds a viewpoint
for the paper's plan (curved, planned for light painting: lightpaint plan without --kinetic).

With --images DIR, also DIR/kinetic_dragon.png: the dragon's light painting and kinetic photo
from the same viewpoint, side by side.

Usage: scripts/kinetic_figures.py build/lightpaint [--out out/kinetic_figures.json]
       [--models a,b] [--images DIR]
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from camera_figures import models  # noqa: E402  (the same eleven models, extracted the same way)

TV = "2400,0,1000,-1.2092,1.2092,-1.2092"
SIZE = "960x540"


def run(cmd, ok_codes=(0,)):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode not in ok_codes:
        raise RuntimeError("%s: %s" % (" ".join(cmd), p.stderr.strip()))
    return p


def one(lp, work, name, path, up, images):
    base = os.path.join(work, name)
    plan_args = [lp, "plan", path, "--up", up, "--display", "tv-50", "--size", "1000",
                 "--exposure", "30"]
    run(plan_args + ["--kinetic", "--out", base + "_plan.json"])
    k = json.loads(run([lp, "kinetic", base + "_plan.json", "--display-pose", TV, "--robot", "ur10",
                        "--exposure", "30", "--out", base + "_kinetic.json", "--json"]).stdout)
    v = k["viewpoints"][0]
    kin_png = base + "_kinetic.png"
    lp_png = base + "_painted.png"
    kin = json.loads(run([lp, "preview", base + "_kinetic.json", "--image-size", SIZE, "--out",
                          kin_png, "--json"]).stdout)
    # The light painting of the same plan from the same camera: the lens of the kinetic file.
    painted = json.loads(run([lp, "preview", base + "_plan.json", "--camera-pose",
                              v["virtual_camera_pose"], "--image-size", SIZE, "--focal-mm", "24",
                              "--compensate", "on", "--out", lp_png, "--json"]).stdout)
    # The paper's plan (curved, for light painting): does kinetic find a viewpoint for it?
    run(plan_args + ["--out", base + "_curved.json"])
    curved = run([lp, "kinetic", base + "_curved.json", "--display-pose", TV, "--robot", "ur10",
                  "--exposure", "30", "--out", base + "_curved_kinetic.json"], ok_codes=(0, 2))
    return {
        "model": name,
        "viewpoint": v["name"],
        "distance_mm": v["distance_mm"],
        "camera_path_mm": v["path_length_mm"],
        "lit_path_mm": v["lit_path_length_mm"],
        "lit_speed_mm_s": v["lit_speed_mm_s"],
        "max_tcp_speed_mm_s": v["max_tcp_speed_mm_s"],
        "min_fov_margin_percent": v["min_fov_margin_percent"],
        "min_display_distance_mm": v["min_display_distance_mm"],
        "largest_view_angle_deg": v["largest_view_angle_deg"],
        "min_clearance_mm": v["sweep"]["min_clearance_mm"] if "min_clearance_mm" in v["sweep"]
        else None,
        "kinetic_seconds": k["seconds"],
        "kinetic_iou": kin["silhouette_iou"],
        "kinetic_mean_error_mm": kin["mean_error_mm"],
        "kinetic_haze": kin["haze"],
        "painted_iou": painted["silhouette_iou"],
        "painted_mean_error_mm": painted["mean_error_mm"],
        "curved_plan_shootable": curved.returncode == 0,
        "images": [lp_png, kin_png],
    }


def side_by_side(pngs, out):
    import cv2
    import numpy as np
    ims = [cv2.imread(p) for p in pngs]
    cv2.imwrite(out, np.hstack(ims))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("lightpaint")
    ap.add_argument("--out", default="out/kinetic_figures.json")
    ap.add_argument("--models", default="")
    ap.add_argument("--images", default="")
    a = ap.parse_args()
    lp = os.path.abspath(a.lightpaint)
    names = [n for n in a.models.split(",") if n]
    with tempfile.TemporaryDirectory() as work:
        todo = models(work, names)
        rows = []
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            futures = [pool.submit(one, lp, work, n, p, up, a.images) for n, p, up in todo]
            for f in futures:
                rows.append(f.result())
                print("kinetic_figures: %s done" % rows[-1]["model"], file=sys.stderr)
        if a.images:
            for r in rows:
                if r["model"] == "ChineseDragon-10kv":
                    os.makedirs(a.images, exist_ok=True)
                    side_by_side(r["images"], os.path.join(a.images, "kinetic_dragon.png"))
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(rows, f, indent=2)
    print("| model | viewpoint (chosen) | camera path, mm (lit) | speed, mm/s (max) | FOV margin | "
          "nearest screen | kinetic photo IoU / error | light painting IoU / error | haze | "
          "paper's curved plan |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %s, %.0f mm away | %.0f (%.0f) | %.1f (%.1f) | %.1f%% | %.0f mm | %.3f / %.3f mm "
              "| %.3f / %.3f mm | %.2f | %s |" % (
                  r["model"], r["viewpoint"].replace(" the framing distance", ""),
                  r["distance_mm"], r["camera_path_mm"], r["lit_path_mm"], r["lit_speed_mm_s"],
                  r["max_tcp_speed_mm_s"], r["min_fov_margin_percent"],
                  r["min_display_distance_mm"], r["kinetic_iou"], r["kinetic_mean_error_mm"],
                  r["painted_iou"], r["painted_mean_error_mm"], r["kinetic_haze"],
                  "shootable" if r["curved_plan_shootable"] else "refused"))


if __name__ == "__main__":
    main()
