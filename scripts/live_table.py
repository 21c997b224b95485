#!/usr/bin/env python3
"""Prints the README's live display tables (Markdown) from live_bench's JSON.

    build/bench/live_bench --benchmark_out=out/live_bench.json --benchmark_out_format=json
    scripts/live_table.py out/live_bench.json
"""
import json
import sys


def main(path):
    rows = {b["name"].split("/iterations")[0]: b for b in json.load(open(path))["benchmarks"]}
    print("\nPose arrival -> frame ready to send (slice, draw as vector data, encode), poses at "
          "500 Hz for 60 s along the dragon's planned sweep, iPad Pro 12.9\" (2732 x 2048)\n")
    print("| model | triangles | poses | lit frames | p50 ms | **p99 ms** | max ms | loop held up |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for key, name in (("ready_latency/dragon", "dragon"),
                      ("ready_latency/dragon_5M", "dragon, Loop-subdivided 4 times")):
        b = rows[key]
        print(f"| {name} | {b['triangles']:,.0f} | {b['poses']:,.0f} | {b['lit']:,.0f} "
              f"| {b['ready_p50_ms']:.2f} | **{b['ready_p99_ms']:.2f}** | {b['ready_max_ms']:.2f} "
              f"| {b['late_wakes']:.0f} |")
    print("\nGoal (issue 15): p99 <= 2 ms for a 3.3M-triangle model at 500 Hz for 60 s.\n")
    print("Bytes per lit frame on the wire, the dragon's every lit station at 2732 x 2048\n")
    print("| mode | frames | **median KB** | p99 KB | max KB | MB/s at 60 fps |")
    print("|---|---:|---:|---:|---:|---:|")
    for mode in ("contour", "slab"):
        b = rows["bandwidth/" + mode]
        print(f"| {mode} | {b['frames']:,.0f} | **{b['median_kb']:.2f}** | {b['p99_kb']:.2f} "
              f"| {b['max_kb']:.2f} | {b['mb_per_s_at_60fps']:.2f} |")
    print("\nGoal: median <= 64 KB per frame (WiFi-safe at 60 fps).\n")
    print("50 ms of injected delay, the display at 20 mm/s along the dragon's path, simulated 60 Hz "
          "display: where the light lands against where the display truly was when lit\n")
    print("| | frames presented | **mean displacement mm** | max mm | pose-to-photon p50 ms |")
    print("|---|---:|---:|---:|---:|")
    for key, name in (("prediction/not_predicted", "without prediction"),
                      ("prediction/predicted", "predicted (latency measured)")):
        b = rows[key]
        print(f"| {name} | {b['presented']:,.0f} | **{b['mean_displacement_mm']:.3f}** "
              f"| {b['max_displacement_mm']:.3f} | {b['photon_p50_ms']:.1f} |")
    print("\nGoal: mean displacement <= 0.1 mm with prediction (1 mm uncompensated).")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/live_bench.json")
