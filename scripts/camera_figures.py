#!/usr/bin/env python3
"""The README's table of camera-aware planning (issue 17): closed models (the bundled ones and
five of CGAL's data set, Debian's libcgal-dev data.tar.gz), each planned for the camera it is
previewed from (lightpaint plan --view V) for the front, three-quarter, side and top views, and
previewed in slab mode (lightpaint preview --mode slab: the plan's camera, view-compensated):
the silhouette IoU against the reference render and the variation of the light the camera
receives per unit of visible surface (received_cv), with the largest viewing angle; and, for the
three-quarter view, the same model planned without the camera (gamma and the uncompensated
photo) beside it.

With --images DIR, also DIR/camera_plan_elephant.png: the elephant from three-quarter planned
without the camera, planned for it, planned for it on the OLED iPad (ipad-pro-13), and the
reference render, side by side.

Usage: scripts/camera_figures.py build/lightpaint [--out out/camera_figures.json] [--models a,b]
       [--images DIR]
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tarfile
import tempfile

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
CGAL_DATA = "/usr/share/doc/libcgal-dev/data.tar.gz"
# Closed (the dragon but for two tiny holes), and elephant-with-holes, which is not.
BUNDLED = ["ChineseDragon-10kv", "triceratops", "cow", "dino", "elephant", "elephant-with-holes"]
OTHERS = ["bunny00", "armadillo", "camel", "bull", "elk"]
VIEWS = ["front", "three-quarter", "side", "top"]
SIZE = "960x540"


def models(work, names):
    out = []
    for n in BUNDLED:
        out.append((n, os.path.join(ROOT, "data", n + ".off"), "y" if n.startswith("Chinese") else "z"))
    if not os.path.exists(CGAL_DATA):
        sys.exit("camera_figures: %s is missing: apt-get install libcgal-demo" % CGAL_DATA)
    with tarfile.open(CGAL_DATA) as tar:
        for name in OTHERS:
            member = tar.getmember("data/meshes/%s.off" % name)
            member.name = name + ".off"
            tar.extract(member, work)
            out.append((name, os.path.join(work, name + ".off"), "z"))
    return [m for m in out if not names or m[0] in names]


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s: %s" % (" ".join(cmd), p.stderr.strip()))
    return json.loads(p.stdout)


def one(lp, work, name, path, up, view, display=None):
    """Plan for `view` (None: without a camera) and preview from it in slab mode."""
    tag = "%s_%s%s" % (name, view or "free", "_" + display if display else "")
    plan = os.path.join(work, tag + ".json")
    cmd = [lp, "plan", path, "--up", up, "--out", plan, "--json"]
    if display:
        cmd += ["--display", display]
    if view:
        cmd += ["--view", view, "--image-size", SIZE]
    pj = run(cmd)
    prev = [lp, "preview", plan, "--mode", "slab", "--json", "--out", os.path.join(work, tag + ".png"),
            "--reference", os.path.join(work, tag + "_ref.png")]
    if not view:
        prev += ["--view", "three-quarter", "--image-size", SIZE]
    vj = run(prev)
    keep = ["silhouette_iou", "received_cv", "brightness_cv", "coverage", "haze", "view_clipped",
            "largest_view_angle_deg"]
    return {"model": name, "view": view or "three-quarter, planned without the camera",
            "gamma": pj["gamma"], "gamma_camera_free": pj.get("gamma_camera_free"),
            "max_view_angle_deg": pj.get("max_view_angle_deg"),
            "beyond_view_fraction": pj.get("beyond_view_fraction"),
            "predicted_haze": pj.get("predicted_haze"),
            "plan_seconds": pj["seconds"], **{k: vj.get(k) for k in keep}}


def side_by_side(paths, out):
    """The pictures in a row, each halved (the system's OpenCV)."""
    code = ("import cv2, numpy, sys; ims = [cv2.imread(p) for p in sys.argv[2:]]; "
            "im = cv2.resize(numpy.hstack(ims), None, fx=0.5, fy=0.5, interpolation=cv2.INTER_AREA); "
            "cv2.imwrite(sys.argv[1], im)")
    subprocess.run(["/usr/bin/python3", "-c", code, out] + paths, check=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("lightpaint")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "camera_figures.json"))
    ap.add_argument("--models", default="")
    ap.add_argument("--images", default="")
    a = ap.parse_args()
    names = [n for n in a.models.split(",") if n]
    with tempfile.TemporaryDirectory() as work:
        jobs = []
        with concurrent.futures.ThreadPoolExecutor(2) as pool:
            for name, path, up in models(work, names):
                for view in VIEWS + [None]:
                    jobs.append(pool.submit(one, a.lightpaint, work, name, path, up, view))
            rows = []
            for k, j in enumerate(jobs):
                rows.append(j.result())
                print("camera_figures: %d/%d %s %s" % (k + 1, len(jobs), rows[-1]["model"],
                                                       rows[-1]["view"]), file=sys.stderr)
        if a.images and any(r["model"] == "elephant" for r in rows):
            path = [m[1] for m in models(work, ["elephant"])][0]
            oled = one(a.lightpaint, work, "elephant", path, "z", "three-quarter", "ipad-pro-13")
            print("camera_figures: the elephant on the OLED iPad: haze %.3f, IoU %.3f" %
                  (oled["haze"], oled["silhouette_iou"]), file=sys.stderr)
            side_by_side([os.path.join(work, n) for n in
                          ("elephant_free.png", "elephant_three-quarter.png",
                           "elephant_three-quarter_ipad-pro-13.png",
                           "elephant_three-quarter_ref.png")],
                         os.path.join(a.images, "camera_plan_elephant.png"))
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(rows, f, indent=1)
    print("| model | front | three-quarter | side | top | three-quarter, planned without the camera "
          "| largest viewing angle | γ three-quarter (camera-free) |")
    print("|---|---|---|---|---|---|---|---|")
    by = {}
    for r in rows:
        by.setdefault(r["model"], {})[r["view"]] = r
    for name, views in by.items():
        cells = ["%.3f / %.2f" % (views[v]["silhouette_iou"], views[v]["received_cv"]) for v in VIEWS]
        free = views["three-quarter, planned without the camera"]
        angle = max(views[v]["max_view_angle_deg"] for v in VIEWS)
        tq = views["three-quarter"]
        print("| %s | %s | %.3f / %.2f | %.1f° | %.3f (%.3f) |" % (
            name, " | ".join(cells), free["silhouette_iou"], free["received_cv"], angle,
            tq["gamma"], tq["gamma_camera_free"]))

if __name__ == "__main__":
    main()
