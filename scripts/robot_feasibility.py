#!/usr/bin/env python3
"""The README's table of sweeps a real arm can run (issue 14): every model in data/ and ten
closed models of CGAL's data set (Debian's libcgal-demo, data.tar.gz), planned for a UR10e and a
UR5e (lightpaint plan --exposure E --robot ARM --mount ..., display 40 mm off the flange, screen
facing away; the plan searches the model's place and heading for the arm) and written as a program (lightpaint program) with the default limits: whether the
10 s exposure is feasible, its peak joint acceleration, its closest approach and pair, the empty
lit frames, gamma, and the shortest feasible exposure of those tried.

Usage: scripts/robot_feasibility.py build/lightpaint [--out out/robot_feasibility.json]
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
OTHERS = ["bull", "camel", "bear", "elk", "hand", "homer", "femur", "armadillo", "man", "knot1"]
MOUNT = "0,0,40,3.14159265,0,0"
SHORTER = [3, 4, 5, 6, 8]
LONGER = [12, 15, 20, 30, 45]


def models(work):
    out = []
    for f in sorted(os.listdir(os.path.join(ROOT, "data"))):
        if f.endswith(".off"):
            out.append((f[:-4], os.path.join(ROOT, "data", f),
                        "y" if f.startswith("ChineseDragon") else "z"))
    if not os.path.exists(CGAL_DATA):
        sys.exit("robot_feasibility: %s is missing: apt-get install libcgal-demo" % CGAL_DATA)
    with tarfile.open(CGAL_DATA) as tar:
        for name in OTHERS:
            member = tar.getmember("data/meshes/%s.off" % name)
            member.name = name + ".off"
            tar.extract(member, work)
            out.append((name, os.path.join(work, name + ".off"), "z"))
    return out


def attempt(lp, work, name, path, up, arm, exposure):
    plan = os.path.join(work, "%s_%s_%g.json" % (name, arm, exposure))
    p = subprocess.run([lp, "plan", path, "--up", up, "--exposure", str(exposure), "--robot", arm,
                        "--mount", MOUNT, "--out", plan, "--json"], capture_output=True, text=True)
    if p.returncode != 0:
        return {"exposure_s": exposure, "feasible": False, "problems": [p.stderr.strip()]}
    pj = json.loads(p.stdout)
    r = subprocess.run([lp, "program", plan, "--robot", arm, "--mount", MOUNT, "--out",
                        os.path.join(work, "%s_%s.script" % (name, arm)), "--json"],
                       capture_output=True, text=True)
    j = json.loads(r.stdout) if r.stdout.strip() else {"feasible": False, "problems": [r.stderr]}
    return {
        "exposure_s": exposure,
        "feasible": bool(j.get("feasible")),
        "problems": j.get("problems", []),
        "peak_joint_accel_rad_s2": max(j.get("joint_accel_rad_s2", [0])),
        "min_clearance_mm": j.get("min_clearance_mm"),
        "clearance_pair": j.get("clearance_pair"),
        "lit_duration_s": j.get("lit_duration_s"),
        "gamma": pj["gamma"],
        "lit_frames": pj["lit_frames"],
        "empty_lit_frames": pj["empty_lit_frames"],
        "max_turn_accel_rad_s2": pj["max_turn_accel_rad_s2"],
        "position_mm": pj["placement"]["position_mm"],
        "heading_deg": pj["placement"]["heading_deg"],
    }


def one(lp, work, model, arm):
    name, path, up = model
    at10 = attempt(lp, work, name, path, up, arm, 10)
    # The shortest feasible exposure of SHORTER (or LONGER when 10 s is not), by bisection:
    # feasibility is taken to grow with the exposure (a slower sweep asks less of the joints).
    tries = sorted(SHORTER if at10["feasible"] else LONGER)
    shortest = 10 if at10["feasible"] else None
    lo, hi = 0, len(tries) - 1
    while lo <= hi:
        mid = (lo + hi) // 2
        if attempt(lp, work, name, path, up, arm, tries[mid])["feasible"]:
            shortest = tries[mid] if shortest is None else min(shortest, tries[mid])
            hi = mid - 1
        else:
            lo = mid + 1
    at10.update({"model": name, "arm": arm, "shortest_feasible_exposure_s": shortest})
    print("%-20s %-6s 10 s: %-5s accel %.2f clearance %s %s empty %s; shortest %s" % (
        name, arm, at10["feasible"], at10.get("peak_joint_accel_rad_s2") or 0,
        at10.get("min_clearance_mm"), at10.get("clearance_pair"), at10.get("empty_lit_frames"),
        shortest), file=sys.stderr, flush=True)
    return at10


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("lightpaint")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "robot_feasibility.json"))
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as work:
        ms = models(work)
        jobs = [(m, arm) for m in ms for arm in ("ur10e", "ur5e")]
        with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
            rows = list(pool.map(lambda x: one(a.lightpaint, work, *x), jobs))
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(rows, f, indent=1)
    print("| model | arm | placed at mm, heading ° | 10 s feasible | peak joint accel rad/s² "
          "| closest approach mm (pair) | empty lit frames | gamma | shortest feasible exposure s |")
    print("|---|---|---|---|---:|---|---:|---:|---:|")
    for r in rows:
        clr = r.get("min_clearance_mm")
        pair = " / ".join(r.get("clearance_pair") or [])
        pos = r.get("position_mm")
        print("| %s | %s | %s | %s | %.2f | %s | %s | %.3f | %s |" % (
            r["model"], r["arm"],
            ("%.0f, %.0f, %.0f; %.0f" % (pos[0], pos[1], pos[2], r["heading_deg"])) if pos else "-",
            "yes" if r["feasible"] else "**no**: " + "; ".join(
                p.split(":")[0] for p in r["problems"])[:80],
            r.get("peak_joint_accel_rad_s2") or 0,
            ("%.1f (%s)" % (clr, pair)) if clr is not None else "-",
            r.get("empty_lit_frames", "-"), r.get("gamma", 0),
            r["shortest_feasible_exposure_s"] if r["shortest_feasible_exposure_s"] else "> 45"))


if __name__ == "__main__":
    main()
