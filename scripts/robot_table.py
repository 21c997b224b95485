#!/usr/bin/env python3
"""The README's robot table: a shoot of the bundled dragon rehearsed on the simulated controller.

Plans the dragon (lightpaint plan defaults, --exposure S), writes the program for each (arm,
strategy: spline, stream, movep), runs it on `lightpaint sim-robot` over loopback with
`lightpaint robot run --plan`, and prints how the recorded display poses followed the plan. (The
servoj program of a 20 s sweep has thousands of motion commands: the simulator refuses it as a
controller would; scripts/program_figures.py shows that.)

usage: scripts/robot_table.py BUILD/lightpaint [--exposure 20] [--out out/robot]
"""
import argparse
import json
import os
import subprocess
import sys

MOUNT = "0,0,40,3.14159265,0,0"  # the display 40 mm off the flange, facing away from it


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    return r.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("lightpaint")
    ap.add_argument("--exposure", type=float, default=20)
    ap.add_argument("--out", default="out/robot")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    model = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data",
                         "ChineseDragon-10kv.off")
    rows = []
    for arm, strategy, hz in (("ur10e", "spline", 500), ("ur10", "spline", 125),
                              ("ur10e", "stream", 500), ("ur10", "movep", 125),
                              ("ur5e", "movep", 500)):
        # Planned for the arm: the model turned to the heading at which it does the sweep best.
        plan = os.path.join(a.out, f"plan_{arm}.json")
        if not os.path.exists(plan):
            run([a.lightpaint, "plan", model, "--up", "y", "--exposure", str(a.exposure),
                 "--robot", arm, "--mount", MOUNT, "--out", plan])
        script = os.path.join(a.out, f"{arm}_{strategy}.script")
        prog = json.loads(run([a.lightpaint, "program", plan, "--robot", arm, "--mount", MOUNT,
                               "--strategy", strategy, "--out", script, "--json"]))
        sim = subprocess.Popen([a.lightpaint, "sim-robot", "--robot", arm, "--rtde-port", "0",
                                "--script-port", "0", "--dashboard-port", "0", "--quiet",
                                "--duration", "600"], stdout=subprocess.PIPE, text=True)
        try:
            ports = json.loads(sim.stdout.readline())
            rec = json.loads(run([a.lightpaint, "robot", "run", script, "--robot", "127.0.0.1",
                                  "--rtde-port", str(ports["rtde_port"]),
                                  "--script-port", str(ports["script_port"]),
                                  "--dashboard-port", str(ports["dashboard_port"]),
                                  "--frequency", str(hz), "--plan", plan, "--json",
                                  "--out", os.path.join(a.out, f"{arm}_{strategy}_poses.csv")]))
        finally:
            sim.terminate()
            sim.wait()
        f = rec["follow"]
        v = prog["lit_speed_mm_s"]
        rows.append(
            f"| {arm} | {strategy} | {prog['script_lines']:,} / {prog['motion_commands']:,} | {prog['joint_speed_fraction'] * 100:.1f}% | "
            f"{max(prog['joint_accel_rad_s2']):.2f} | {prog['min_singularity_margin']:.2f} | "
            f"{rec['samples']:,} at {rec['measured_hz']:.1f} Hz | {f['max_mm']:.4f} | {f['max_deg']:.4f} | "
            f"{v:.3f} | {(f['lit_speed_mm_s'] / v - 1) * 100:+.2f}% | "
            f"{(f['worst_window_speed_mm_s'] / v - 1) * 100:+.2f}% | {rec['stalls']} / {rec['reconnects']} |")
    print(f"Dragon, `lightpaint plan --up y --exposure {a.exposure:g} --robot ARM --mount ...`, display 40 mm off the flange.\n")
    print("| arm | strategy | lines / motion commands | busiest joint (of rated speed) | max joint accel rad/s² | "
          "singularity margin | samples | max from plan mm | max from plan ° | lit speed mm/s | "
          "lit speed error | worst 0.25 s window | stalls / reconnects |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
