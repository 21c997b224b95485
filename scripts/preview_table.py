#!/usr/bin/env python3
"""Prints the README's long-exposure simulation table (Markdown) from preview_bench's JSON.

    build/bench/preview_bench --benchmark_out=out/preview_bench.json --benchmark_out_format=json
    scripts/preview_table.py out/preview_bench.json
"""
import json
import sys


def main(path):
    print("\n50 s exposure at 60 fps (3000 frames), 1920 x 1080 camera, three-quarter view, "
          "dino subdivided twice (125,248 triangles), iPad Pro 12.9\", one thread\n")
    print("| mode | lit px per frame | p95 error mm | coverage | silhouette IoU | haze | **seconds** |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for b in json.load(open(path))["benchmarks"]:
        name = b["name"].split("/iterations")[0].split("/")[-1]
        print(f"| {name} | {b['lit_px_per_frame']:,.0f} | {b['p95_error_mm']:.3f} "
              f"| {b['coverage']:.4f} | {b['silhouette_iou']:.4f} | {b['haze']:.3f} "
              f"| **{b['real_time']:.2f}** |")
    print("\nGoal (issue 5): 3000 frames at 1920 x 1080 for a 100k-triangle model in <= 10 s.")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/preview_bench.json")
