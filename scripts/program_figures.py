#!/usr/bin/env python3
"""The README's tables of programs a real UR controller runs (issue 31).

1. Sizes: every bundled model and five of CGAL's (camera_figures.py's eleven), planned for each
   arm (lightpaint plan --exposure 30 --robot ARM --mount ...), and written by lightpaint program
   at 10, 30 and 60 s exposures with the default strategy (spline) and as a stream control
   script: lines, bytes, motion commands, segments, the fit against the plan.
2. On the faithful simulator (lightpaint sim-robot over loopback), the demo's model (the bundled
   dragon) planned for a UR10e, a UR10 and a UR5e: robot run --plan's figures for the spline
   program, the stream, and the old servoj program (refused by the simulator's limit, and warned
   by robot run before sending); the display's measured pose against the plan over the lit part,
   and register 24 against the arm's arrival at the lit part's ends, in controller periods.
3. The stream with lightpaint's sender stopped for 300 ms (SIGSTOP) mid-sweep, with a 0.25 s and
   a 1 s buffer; an e-Series in local control; lightpaint shoot on the simulator (shown.png).

usage: scripts/program_figures.py BUILD/lightpaint [--out out/program_figures.json]
       [--models a,b] [--work out/program_figures] [--no-sizes | --no-sim]
"""
import argparse
import concurrent.futures
import json
import os
import re
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from camera_figures import models  # noqa: E402  (the same eleven models, extracted the same way)

MOUNT = "0,0,40,3.14159265,0,0"  # the display 40 mm off the flange, facing away from it
ARMS = [("ur10", 125), ("ur10e", 500), ("ur5e", 500)]
EXPOSURES = [10, 30, 60]


def run(cmd, ok=(0,)):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode not in ok:
        raise RuntimeError("%s (%d): %s" % (" ".join(cmd), p.returncode, p.stderr.strip()))
    return p


def plan_for(lp, work, model, arm):
    name, path, up = model
    plan = os.path.join(work, "%s_%s.json" % (name, arm))
    if not os.path.exists(plan):
        p = subprocess.run([lp, "plan", path, "--up", up, "--exposure", "30", "--robot", arm,
                            "--mount", MOUNT, "--out", plan], capture_output=True, text=True)
        if p.returncode != 0:
            return None, p.stderr.strip().splitlines()[-1]
    return plan, None


def sizes(lp, work, model, arm):
    """Programs of one model for one arm at each exposure, spline and stream."""
    plan, why = plan_for(lp, work, model, arm)
    rows = []
    for e in EXPOSURES:
        row = {"model": model[0], "arm": arm, "exposure_s": e}
        if not plan:
            row["refused"] = "plan: " + why
            rows.append(row)
            continue
        for strategy in ("spline", "stream"):
            out = os.path.join(work, "%s_%s_%d_%s.script" % (model[0], arm, e, strategy))
            p = subprocess.run([lp, "program", plan, "--robot", arm, "--mount", MOUNT,
                                "--exposure", str(e), "--strategy", strategy, "--out", out,
                                "--json"], capture_output=True, text=True)
            if p.returncode != 0:
                j = json.loads(p.stdout) if p.stdout.strip() else {}
                row["refused"] = "; ".join(j.get("problems", [])) or p.stderr.strip()
                break
            j = json.loads(p.stdout)
            row[strategy] = {k: j[k] for k in ("script_lines", "script_bytes", "motion_commands",
                                               "segments", "spline_error_mm", "spline_error_deg")}
            row["sweep_s"] = j["duration_s"]
        rows.append(row)
    return rows


class Sim:
    def __init__(self, lp, arm, *extra):
        self.p = subprocess.Popen([lp, "sim-robot", "--robot", arm, "--rtde-port", "0",
                                   "--script-port", "0", "--dashboard-port", "0", "--duration",
                                   "900", *extra], stdout=subprocess.PIPE,
                                  stderr=subprocess.PIPE, text=True)
        self.ports = json.loads(self.p.stdout.readline())

    def where(self):
        return ["--robot", "127.0.0.1", "--rtde-port", str(self.ports["rtde_port"]),
                "--script-port", str(self.ports["script_port"]),
                "--dashboard-port", str(self.ports["dashboard_port"])]

    def close(self):
        self.p.terminate()
        _, err = self.p.communicate()
        return err


def rehearse(lp, work, arm, hz, strategy, plan, extra=()):
    script = os.path.join(work, "demo_%s_%s.script" % (arm, strategy))
    prog = json.loads(run([lp, "program", plan, "--robot", arm, "--mount", MOUNT, "--strategy",
                           strategy, "--out", script, "--json"]).stdout)
    sim = Sim(lp, arm)
    try:
        p = run([lp, "robot", "run", script, *sim.where(), "--frequency", str(hz), "--plan", plan,
                 "--json", *extra], ok=(0, 1))
    finally:
        log = sim.close()
    out = {"arm": arm, "strategy": strategy, "lines": prog["script_lines"],
           "bytes": prog["script_bytes"], "motion_commands": prog["motion_commands"],
           "exit": p.returncode, "warned": "warning:" in p.stderr}
    if p.returncode == 0 or p.stdout.strip():
        try:
            j = json.loads(p.stdout)
            f = j["follow"]
            period_ms = 1000.0 / j["controller_rate_hz"]
            out.update(max_mm=f["max_mm"], max_deg=f["max_deg"],
                       lit_on_periods=f["lit_on_after_arrival_ms"] / period_ms,
                       lit_off_periods=f["lit_off_after_leaving_ms"] / period_ms,
                       gap_periods=f["lit_window_sample_gap_ms"] / period_ms,
                       samples=j["samples"], hz=j["controller_rate_hz"])
            if "stream" in j:
                out["stream"] = {k: j["stream"][k] for k in ("ended", "sent", "segments",
                                                             "min_buffer_ms")}
        except (json.JSONDecodeError, KeyError):
            pass
    if p.returncode != 0:
        out["error"] = p.stderr.strip().splitlines()[-1]
        out["controller"] = [l for l in log.splitlines() if "refused" in l or "protective" in l]
    return out


def stall(lp, work, plan, buffer_s):
    """The stream with robot run's process stopped 300 ms, 8 s into the sweep."""
    script = os.path.join(work, "demo_ur10e_stream.script")
    sim = Sim(lp, "ur10e")
    try:
        p = subprocess.Popen([lp, "robot", "run", script, *sim.where(), "--frequency", "500",
                              "--plan", plan, "--stream-buffer", str(buffer_s), "--json"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(1 + 7 + 8)  # the approach (movej from home, up to 7 s), 8 s of sweep
        os.kill(p.pid, signal.SIGSTOP)
        time.sleep(0.3)
        os.kill(p.pid, signal.SIGCONT)
        out, err = p.communicate(timeout=300)
    finally:
        log = sim.close()
    j = json.loads(out)
    return {"buffer_s": buffer_s, "exit": p.returncode, "stream": j["stream"]["ended"],
            "message": j["stream"]["message"],
            "min_buffer_ms": j["stream"]["min_buffer_ms"],
            "max_mm": j["follow"]["max_mm"], "max_deg": j["follow"]["max_deg"],
            "protective_stop": "protective stop" in log,
            "braked": "braking along the path" in log}


def local_control(lp, work, plan):
    script = os.path.join(work, "demo_ur10e_spline.script")
    sim = Sim(lp, "ur10e", "--local-control")
    try:
        p = run([lp, "robot", "run", script, *sim.where(), "--plan", plan], ok=(2,))
    finally:
        log = sim.close()
    return {"exit": p.returncode, "message": p.stderr.strip(),
            "program_received": "script received" in log or "ignored" in log}


def shoot(lp, work, plan):
    script = os.path.join(work, "demo_ur10e_spline.script")
    out = os.path.join(work, "shoot")
    if os.path.exists(out):
        for f in os.listdir(out):
            os.remove(os.path.join(out, f))
        os.rmdir(out)
    sim = Sim(lp, "ur10e")
    try:
        p = run([lp, "shoot", plan, script, *sim.where(), "--display", "none", "--out", out,
                 "--json"])
    finally:
        sim.close()
    j = json.loads(p.stdout.strip().splitlines()[-1])
    pv = json.loads(run([lp, "preview", plan, "--out", os.path.join(work, "planned.png"),
                         "--json"]).stdout)
    return {"end": j["end"], "shown": {k: j["preview"].get(k) for k in
                                       ("p95_error_mm", "coverage", "silhouette_iou")},
            "planned": {k: pv.get(k) for k in ("p95_error_mm", "coverage", "silhouette_iou")}}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("lightpaint")
    ap.add_argument("--out", default="out/program_figures.json")
    ap.add_argument("--work", default="out/program_figures")
    ap.add_argument("--models", default="")
    ap.add_argument("--no-sizes", action="store_true", help="only the rehearsals on the simulator")
    ap.add_argument("--no-sim", action="store_true", help="only the programs' sizes")
    a = ap.parse_args()
    lp = os.path.abspath(a.lightpaint)
    os.makedirs(a.work, exist_ok=True)
    todo = models(a.work, [n for n in a.models.split(",") if n])
    t0 = time.time()
    result = {"sizes": []}
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        jobs = [] if a.no_sizes else [pool.submit(sizes, lp, a.work, m, arm) for m in todo
                                      for arm, _ in ARMS]
        for k, job in enumerate(jobs):
            result["sizes"] += job.result()
            print("sizes: %d of %d (%.0f s)" % (k + 1, len(jobs), time.time() - t0),
                  file=sys.stderr)
    dragon = [m for m in todo if m[0].startswith("ChineseDragon")]
    if dragon and not a.no_sim:
        result["sim"] = []
        for arm, hz in ARMS:
            plan, why = plan_for(lp, a.work, dragon[0], arm)
            if not plan:
                result["sim"].append({"arm": arm, "refused": why})
                continue
            for strategy in ("spline", "stream", "servoj"):
                result["sim"].append(rehearse(lp, a.work, arm, hz, strategy, plan))
                print("sim: %s %s (%.0f s)" % (arm, strategy, time.time() - t0), file=sys.stderr)
        plan, _ = plan_for(lp, a.work, dragon[0], "ur10e")
        result["stall"] = [stall(lp, a.work, plan, b) for b in (0.25, 1.0)]
        result["local_control"] = local_control(lp, a.work, plan)
        result["shoot"] = shoot(lp, a.work, plan)
    result["seconds"] = time.time() - t0
    with open(a.out, "w") as f:
        json.dump(result, f, indent=1)
    print_tables(result)


def print_tables(r):
    # One row per model and arm: each exposure's spline program (lines, KB, segments) or why it
    # was refused, the worst fit, and the stream control script.
    rows = {}
    for x in r["sizes"]:
        rows.setdefault((x["model"], x["arm"]), []).append(x)
    if rows:
        print("| model | arm | " + " | ".join("%d s: lines, KB (segments)" % e for e in EXPOSURES) +
              " | worst fit | stream control script |")
        print("|---|---|" + "---:|" * len(EXPOSURES) + "---:|---:|")
    for (model, arm), xs in rows.items():
        cells, fit, stream = [], (0, 0), "-"
        for x in sorted(xs, key=lambda y: y["exposure_s"]):
            if "refused" in x:
                why = x["refused"]
                m = re.search(r"joint (\d) would accelerate at ([\d.]+) rad/s", why)
                cells.append("refused: %s" % (
                    "joint %s at %s rad/s²" % m.groups() if m else
                    "plan" if why.startswith("plan:") else why.split(":")[0][:40]))
                continue
            sp = x["spline"]
            cells.append("%d, %.1f (%d)" % (sp["script_lines"], sp["script_bytes"] / 1000,
                                            sp["segments"]))
            fit = (max(fit[0], sp["spline_error_mm"]), max(fit[1], sp["spline_error_deg"]))
            stream = "%d lines, %.1f KB" % (x["stream"]["script_lines"],
                                            x["stream"]["script_bytes"] / 1000)
        print("| %s | %s | %s | %.4f mm, %.4f° | %s |" % (model, arm, " | ".join(cells), fit[0],
                                                       fit[1], stream))
    ok = [x for x in r["sizes"] if "spline" in x]
    if ok:
        print("\nworst: spline %d lines, %.1f KB; stream %d lines; %d of %d programs written "
              "(the rest refused by the arm's checks)" % (
                  max(x["spline"]["script_lines"] for x in ok),
                  max(x["spline"]["script_bytes"] for x in ok) / 1000,
                  max(x["stream"]["script_lines"] for x in ok), len(ok), len(r["sizes"])))
    if "sim" in r:
        print("\n| arm | program | lines | on the simulator | display vs plan (lit) | "
              "register 24 lit / off after the arm |")
        print("|---|---|---:|---|---:|---:|")
        for x in r["sim"]:
            if "refused" in x:
                print("| %s | | | plan refused: %s | | |" % (x["arm"], x["refused"][:80]))
                continue
            if x["exit"] != 0:
                print("| %s | %s | %d | refused: %s%s | | |" % (
                    x["arm"], x["strategy"], x["lines"], x["error"][:100],
                    " (robot run warned first)" if x["warned"] else ""))
                continue
            print("| %s | %s | %d | played, %d samples at %.0f Hz | %.4f mm, %.4f° | %.2f / %.2f "
                  "periods%s |" % (x["arm"], x["strategy"], x["lines"], x["samples"], x["hz"],
                                   x["max_mm"], x["max_deg"], x["lit_on_periods"],
                                   x["lit_off_periods"],
                                   " (samples %.0f periods apart there)" % x["gap_periods"]
                                   if x.get("gap_periods", 0) > 1.5 else ""))
    for s in r.get("stall", []):
        print("\nstream, sender stopped 300 ms, %.2f s buffer: %s (the buffer held at least %.0f ms); "
              "display vs path %.4f mm, %.4f°; braked %s; protective stop %s" % (
                  s["buffer_s"], s["stream"], s["min_buffer_ms"], s["max_mm"], s["max_deg"],
                  s["braked"], s["protective_stop"]))
    if "local_control" in r:
        lc = r["local_control"]
        print("\nlocal control: exit %d, nothing sent (%s): %s" % (
            lc["exit"], not lc["program_received"], lc["message"]))
    if "shoot" in r:
        s = r["shoot"]
        print("\nshoot on the simulator (%s): shown.png p95 %.3f mm, coverage %.4f, IoU %.4f; the "
              "plan's preview p95 %.3f mm, coverage %.4f, IoU %.4f" % (
                  s["end"], s["shown"]["p95_error_mm"], s["shown"]["coverage"],
                  s["shown"]["silhouette_iou"], s["planned"]["p95_error_mm"],
                  s["planned"]["coverage"], s["planned"]["silhouette_iou"]))
    print("\n(%.0f s)" % r["seconds"])


if __name__ == "__main__":
    main()
