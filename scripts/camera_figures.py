#!/usr/bin/env python3
"""The README's table of camera-aware planning (issue 17): closed models (the bundled ones and
five of CGAL's data set, Debian's libcgal-dev data.tar.gz), each planned for the camera it is
previewed from (lightpaint plan --view V) for the front, three-quarter, side and top views, and
previewed in slab mode (lightpaint preview --mode slab: the plan's camera, view-compensated):
the silhouette IoU against the reference render and the variation of the light the camera
receives per unit of visible surface (received_cv), with the largest viewing angle; and, for the
three-quarter view, the same model planned without the camera (gamma and the uncompensated
photo) beside it.

Usage: scripts/camera_figures.py build/lightpaint [--out out/camera_figures.json] [--models a,b]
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
BUNDLED = ["ChineseDragon-10kv", "triceratops", "cow", "dino", "elephant"]  # closed (the dragon
# but for two tiny holes); elephant-with-holes is not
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


def one(lp, work, name, path, up, view):
    """Plan for `view` (None: without a camera) and preview from it in slab mode."""
    tag = "%s_%s" % (name, view or "free")
    plan = os.path.join(work, tag + ".json")
    cmd = [lp, "plan", path, "--up", up, "--out", plan, "--json"]
    if view:
        cmd += ["--view", view, "--image-size", SIZE]
    pj = run(cmd)
    prev = [lp, "preview", plan, "--mode", "slab", "--json", "--out", os.path.join(work, tag + ".png")]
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


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("lightpaint")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "camera_figures.json"))
    ap.add_argument("--models", default="")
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
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(rows, f, indent=1)
    print("| model | view | silhouette IoU | received light CV | largest viewing angle | γ (camera-free γ) |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        g = "%.3f" % r["gamma"]
        if r["gamma_camera_free"] is not None:
            g += " (%.3f)" % r["gamma_camera_free"]
        ang = "%.1f°" % r["max_view_angle_deg"] if r["max_view_angle_deg"] is not None else "–"
        print("| %s | %s | %.3f | %.3f | %s | %s |" % (r["model"], r["view"], r["silhouette_iou"],
                                                     r["received_cv"], ang, g))


if __name__ == "__main__":
    main()
