#!/usr/bin/env python3
"""The README's check of the live loop's prediction through the photo of what was shown: the
bundled dragon planned at 20 mm/s, the plan's clock with 50 ms of injected delay on a simulated
60 Hz display (lightpaint live --log), then lightpaint preview --frame-log on each log. Prints a
Markdown table.

    scripts/frame_log_delay.py build/lightpaint [--work out/frame-log-delay]
"""
import argparse
import json
import os
import subprocess
import sys


def run(args):
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("failed (%d): %s\n%s" % (r.returncode, " ".join(args), r.stderr))
    return r.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("lightpaint")
    ap.add_argument("--work", default="out/frame-log-delay")
    a = ap.parse_args()
    lp = a.lightpaint
    os.makedirs(a.work, exist_ok=True)
    here = os.path.dirname(os.path.abspath(__file__))
    plan = os.path.join(a.work, "plan.json")
    run([lp, "plan", os.path.join(here, "..", "data", "ChineseDragon-10kv.off"), "--speed", "20",
         "--out", plan])
    rows = []
    for name, flags in (("without prediction", ["--no-predict"]),
                        ("predicted (latency measured)", [])):
        log = os.path.join(a.work, "frames%s.csv" % ("-raw" if flags else ""))
        out = run([lp, "live", plan, "--clock", "--display", "none", "--inject-delay-ms", "50",
                   "--log", log, "--json"] + flags)
        live = json.loads(out.strip().splitlines()[-1])
        photo = os.path.join(a.work, "shown%s.png" % ("-raw" if flags else ""))
        pv = json.loads(run([lp, "preview", plan, "--frame-log", log, "--out", photo, "--json"]))
        rows.append((name, live, pv))
    print("\n50 ms of injected delay, the display at 20 mm/s along the dragon's path, simulated 60 "
          "Hz display: the photo of what was shown (`lightpaint preview --frame-log`)\n")
    print("| | frames shown | **mean displacement of the light mm** | error to the surface mm "
          "| coverage | silhouette IoU | live's own figure mm |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name, live, pv in rows:
        print("| %s | %d | **%.3f** | %.3f | %.3f | %.3f | %.3f |"
              % (name, pv["frames"], pv["mean_displacement_mm"], pv["mean_error_mm"],
                 pv["coverage"], pv["silhouette_iou"], live["mean_displacement_mm"]))
    print("\nGoal (issue 15): mean displacement <= 0.1 mm with prediction (1 mm uncompensated).\n")


if __name__ == "__main__":
    main()
