#!/usr/bin/env python3
"""Prints the README's planning table (Markdown) from planning_bench's JSON output.

    build/bench/planning_bench --benchmark_out=out/planning_bench.json --benchmark_out_format=json
    scripts/plan_table.py out/planning_bench.json
"""
import json
import sys


def main(path):
    print("\nWhole plan (default options: iPad Pro 12.9\", 200 mm, 10 mm/s at 60 fps), mean of 3 runs, one thread\n")
    print("| model | triangles | gamma | coverage | sweep valid | stations | skeleton s | **plan s** |")
    print("|---|---:|---:|---:|---|---:|---:|---:|")
    for b in json.load(open(path))["benchmarks"]:
        name = b["name"].split("/iterations")[0].split("/", 1)[1]
        print(f"| {name} | {int(b['triangles']):,} | {b['gamma']:.3f} | {b['coverage']:.3f} "
              f"| {'yes' if b['valid'] else 'NO'} | {int(b['stations']):,} | {b['skeleton_s']:.2f} "
              f"| **{b['real_time'] / 1000.0:.2f}** |")
    print("\nThe paper's Table 1: gamma 0.536 to 0.863 over ten models (no times given).")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/planning_bench.json")
