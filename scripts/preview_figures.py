#!/usr/bin/env python3
"""The README's simulated-photo figures: every mode and imperfection of `lightpaint preview` on
one plan, as a Markdown table of the fidelity figures, and the pictures into a folder.

    make demo                       # writes out/demo/plan.json
    scripts/preview_figures.py build/lightpaint out/demo/plan.json docs/images
"""
import json
import os
import subprocess
import sys

VARIANTS = [
    # name, flags, picture (or None)
    ("slab (default)", [], "preview_slab.png"),
    ("contour (the paper)", ["--mode", "contour"], "preview_contour.png"),
    ("slab + occlusion", ["--occlusion"], "preview_occlusion.png"),
    ("slab + uniform brightness", ["--uniform"], None),
    ("latency 30 ms", ["--latency-ms", "30"], "preview_latency.png"),
    ("speed ripple 5 % at 1.5 Hz, real-time slicing", ["--speed-ripple", "0.05"], None),
    ("speed ripple 5 % at 1.5 Hz, pre-rendered video", ["--speed-ripple", "0.05", "--prerendered"],
     "preview_prerendered.png"),
    ("calibration off by 0.5°, 1 mm", ["--calib-error", "0.5,1"], "preview_calib.png"),
    ("display 100,000:1 (OLED-like black)", ["--contrast", "100000"], "preview_oled.png"),
]


def main(binary, plan, outdir, size="960x540"):
    os.makedirs(outdir, exist_ok=True)
    rows = []
    for name, flags, picture in VARIANTS:
        cmd = [binary, "preview", plan, "--image-size", size, "--view", "three-quarter", "--json",
               "--out", "/tmp/lightpaint-figure.png"]
        if picture:
            cmd += ["--compare", f"{outdir}/{picture}"]
        j = json.loads(subprocess.run(cmd + flags, check=True, capture_output=True, text=True).stdout)
        rows.append((name, j, picture))
    print(f"\n`lightpaint preview {plan} --image-size {size} --view three-quarter ...`, "
          f"{rows[0][1]['frames']} frames ({rows[0][1]['exposure_s']:.1f} s exposure)\n")
    print("| variant | p95 error mm | mean error mm | displacement mm | coverage | silhouette IoU "
          "| brightness CV | haze | s |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for name, j, picture in rows:
        label = f"[{name}](docs/images/{picture})" if picture else name
        print(f"| {label} | {j['p95_error_mm']:.3f} | {j['mean_error_mm']:.3f} "
              f"| {j['mean_displacement_mm']:.3f} | {j['coverage']:.4f} | {j['silhouette_iou']:.4f} "
              f"| {j['brightness_cv']:.3f} | {j['haze']:.3f} | {j['seconds']:.1f} |")


if __name__ == "__main__":
    main(*sys.argv[1:])
