#!/usr/bin/env python3
"""Prints the README's slicing tables (Markdown) from slicing_bench's JSON output.

    build/bench/slicing_bench --benchmark_out=out/slicing_bench.json --benchmark_out_format=json
    scripts/bench_tables.py out/slicing_bench.json
"""
import json
import sys

MESHES = ["triceratops", "dragon", "dragon52k", "dragon208k", "dragon832k", "dragon3.3M"]
# The paper's Table 2 (ms): the nearest size it lists, octree and traversal.
PAPER = {"triceratops": (2424, 1.14, 1.27), "dragon": (16762, 2.35, 3.62),
         "dragon52k": (47730, 3.28, 9.91), "dragon208k": (213504, 11.21, 37.27),
         "dragon832k": (527916, 21.48, 84.90), "dragon3.3M": (2565012, 128.09, 425.50)}


def main(path):
    rows = {}
    for b in json.load(open(path))["benchmarks"]:
        name = b["name"].split("/min_time")[0].split("/iterations")[0]
        rows[name] = b

    def med(kind, method, mesh):
        return rows[f"slice/{kind}/{method}/{mesh}"]["median_us"] / 1000.0

    for kind, title in (("random", "random planes"), ("sweep", "consecutive planes of a sweep")):
        print(f"\nSlice + stitch, {title}: median ms per plane, one thread\n")
        print("| mesh | triangles | crossed | traversal | octree (level) | **bvh** | CGAL | bvh vs CGAL |"
              + (" paper octree / traversal (size) |" if kind == "random" else ""))
        print("|---|---:|---:|---:|---:|---:|---:|---:|" + ("---:|" if kind == "random" else ""))
        for m in MESHES:
            b = rows[f"slice/{kind}/bvh/{m}"]
            o = rows[f"slice/{kind}/octree/{m}"]
            line = (f"| {m} | {int(b['triangles']):,} | {b['crossed']:.0f} | {med(kind, 'traversal', m):.3f} "
                    f"| {med(kind, 'octree', m):.3f} ({int(o['level'])}) | **{med(kind, 'bvh', m):.3f}** "
                    f"| {med(kind, 'cgal', m):.3f} | {med(kind, 'cgal', m) / med(kind, 'bvh', m):.1f}x |")
            if kind == "random":
                size, po, pt = PAPER[m]
                line += f" {po} / {pt} ({size:,}) |"
            print(line)

    print("\nStructure build, ms (traversal and octree include the shared preparation)\n")
    print("| mesh | traversal | octree | **bvh** | CGAL (AABB tree) |")
    print("|---|---:|---:|---:|---:|")
    for m in MESHES:
        t = [rows[f"build/{x}/{m}"]["real_time"] for x in ("traversal", "octree", "bvh", "cgal")]
        print(f"| {m} | {t[0]:.1f} | {t[1]:.1f} | **{t[2]:.1f}** | {t[3]:.1f} |")

    print("\nOctree level study (Table 2 re-measured): mean ms per random plane by level; best in bold\n")
    print("| mesh | " + " | ".join(f"L{l}" for l in range(8)) + " |")
    print("|---|" + "---:|" * 8)
    for m in MESHES:
        times = [rows[f"octree_level/{l}/{m}"]["real_time"] / 1000.0 for l in range(8)]
        best = min(range(8), key=lambda l: times[l])
        cells = [f"**{t:.3f}**" if l == best else f"{t:.3f}" for l, t in enumerate(times)]
        print(f"| {m} | " + " | ".join(cells) + " |")

    print("\nDisplay frame (slice + draw the contour at 2732 x 2048, solid colour), the sweep's planes:"
          " ms per frame, one thread\n")
    print("| mesh | triangles | lit pixels | median | p95 |")
    print("|---|---:|---:|---:|---:|")
    for m in MESHES:
        r = rows.get(f"frame/sweep/{m}")
        if r:
            print(f"| {m} | {int(r['triangles']):,} | {int(r['lit_px']):,} | "
                  f"**{r['median_us'] / 1000:.2f}** | {r['p95_us'] / 1000:.2f} |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/slicing_bench.json")
