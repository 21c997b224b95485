#!/usr/bin/env python3
"""The README's table of colours (issue 19): models the script writes itself from the bundled
meshes, each coloured as real files carry colours, then planned for a three-quarter camera
(lightpaint plan --view three-quarter, 200 mm, the default iPad) and photographed from it in the
model's colours (lightpaint preview --color texture, view-compensated): the photo's mean colour
over the model against the area-weighted mean colour of the model's surface (lightpaint info's
mean_surface_color), as hue apart and saturation kept, on an OLED-like display (--contrast
1000000) and on the iPad's own LCD contrast (its black glow washes colour out). And the same
photo of a plan made without the camera: the display then faces the camera at some stations and
away from it at others, the light the camera receives is uneven (received CV), and the photo's
colour mix leans to the parts it sees brightest.

The models:
  cow, OBJ + MTL whose map_Kd names COW.TGA (upper case) beside cow.tga: a TGA texture found
       without regard to case;
  triceratops, OBJ with a BMP texture;
  elephant, OBJ with two materials: its front half a PNG texture, its back half a plain Kd;
  dragon, glTF of two meshes under two nodes: one with a baseColorFactor, one with an embedded
       PNG texture times a factor;
  dino, binary PLY with per-vertex colours (uchar), a gradient along its length.

With --images DIR, also DIR/colours.png: the photos side by side (OLED).

Usage: scripts/colour_figures.py build/lightpaint [--out out/colour_figures.json] [--images DIR]
"""
import argparse
import base64
import colorsys
import concurrent.futures
import json
import os
import struct
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data")


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s: %s" % (" ".join(cmd), p.stderr.strip()))
    return p


def read_off(path):
    words = []
    with open(path) as f:
        for line in f:
            line = line.split("#")[0]
            words.extend(line.split())
    assert words[0].endswith("OFF")
    colours = "C" in words[0]
    nv, nf = int(words[1]), int(words[2])
    i = 4
    v = []
    per = 3 + (4 if colours else 0)
    for _ in range(nv):
        v.append([float(x) for x in words[i:i + 3]])
        i += per
    f = []
    for _ in range(nf):
        n = int(words[i])
        idx = [int(x) for x in words[i + 1:i + 1 + n]]
        i += 1 + n
        for k in range(2, n):
            f.append([idx[0], idx[k - 1], idx[k]])
    return np.array(v, float), np.array(f, int)


def hue_texture(w=64, h=64):
    """A texture of colour bands: hue across, lighter down (RGB uint8, rows top to bottom)."""
    img = np.zeros((h, w, 3), np.uint8)
    for y in range(h):
        for x in range(w):
            r, g, b = colorsys.hsv_to_rgb(0.05 + 0.25 * x / w, 0.9, 0.6 + 0.4 * y / h)
            img[y, x] = (int(r * 255), int(g * 255), int(b * 255))
    return img


def write_tga(path, rgb):
    h, w, _ = rgb.shape
    with open(path, "wb") as f:
        f.write(struct.pack("<BBBHHBHHHHBB", 0, 0, 2, 0, 0, 0, 0, 0, w, h, 24, 0x20))
        f.write(rgb[:, :, ::-1].tobytes())


def write_image(path, rgb):
    import cv2
    if path.lower().endswith(".tga"):
        write_tga(path, rgb)
    else:
        cv2.imwrite(path, rgb[:, :, ::-1].copy())


def planar_uv(v):
    lo, hi = v.min(0), v.max(0)
    ext = np.argsort(hi - lo)[::-1]  # the two longest axes
    return (v[:, ext[:2]] - lo[ext[:2]]) / (hi - lo)[ext[:2]]


def write_obj(path, v, f, uv, groups):
    """groups: [(material, faces)], faces index v; uv per vertex (or None)."""
    with open(path, "w") as out:
        out.write("mtllib %s\n" % (os.path.splitext(os.path.basename(path))[0] + ".mtl"))
        for p in v:
            out.write("v %.6f %.6f %.6f\n" % tuple(p))
        if uv is not None:
            for t in uv:
                out.write("vt %.6f %.6f\n" % tuple(t))
        for mat, faces in groups:
            out.write("usemtl %s\n" % mat)
            for t in faces:
                if uv is not None:
                    out.write("f %d/%d %d/%d %d/%d\n" % (t[0] + 1, t[0] + 1, t[1] + 1, t[1] + 1,
                                                         t[2] + 1, t[2] + 1))
                else:
                    out.write("f %d %d %d\n" % tuple(t + 1))


def write_gltf(path, meshes, png):
    """meshes: [(v, f, uv or None, material dict)]; one texture (png bytes) for index 0."""
    buf = b""
    views, accessors, gl_meshes, nodes, materials = [], [], [], [], []

    def add(data, type_, ctype, minmax=False):
        nonlocal buf
        while len(buf) % 4:
            buf += b"\0"
        views.append({"buffer": 0, "byteOffset": len(buf), "byteLength": len(data.tobytes())})
        acc = {"bufferView": len(views) - 1, "componentType": ctype, "count": len(data),
               "type": type_}
        if minmax:
            acc["min"] = data.min(0).tolist()
            acc["max"] = data.max(0).tolist()
        buf += data.tobytes()
        accessors.append(acc)
        return len(accessors) - 1

    for i, (v, f, uv, mat) in enumerate(meshes):
        attrs = {"POSITION": add(v.astype(np.float32), "VEC3", 5126, True)}
        if uv is not None:
            attrs["TEXCOORD_0"] = add(uv.astype(np.float32), "VEC2", 5126)
        ind = add(f.astype(np.uint32).reshape(-1), "SCALAR", 5125)
        materials.append(mat)
        gl_meshes.append({"primitives": [{"attributes": attrs, "indices": ind, "material": i}]})
        nodes.append({"mesh": i})
    doc = {"asset": {"version": "2.0"}, "scene": 0,
           "scenes": [{"nodes": list(range(len(nodes)))}], "nodes": nodes, "meshes": gl_meshes,
           "materials": materials, "textures": [{"source": 0}],
           "images": [{"uri": "data:image/png;base64," + base64.b64encode(png).decode()}],
           "buffers": [{"byteLength": len(buf),
                        "uri": "data:application/octet-stream;base64," +
                        base64.b64encode(buf).decode()}],
           "bufferViews": views, "accessors": accessors}
    with open(path, "w") as out:
        json.dump(doc, out)


def write_ply(path, v, f, rgb):
    with open(path, "wb") as out:
        out.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
                   "property float x\nproperty float y\nproperty float z\n"
                   "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                   "element face %d\nproperty list uchar int vertex_indices\nend_header\n"
                   % (len(v), len(f))).encode())
        for p, c in zip(v, rgb):
            out.write(struct.pack("<fffBBB", *p, *c))
        for t in f:
            out.write(struct.pack("<Biii", 3, *t))


def make_models(work):
    tex = hue_texture()
    out = []
    # cow: TGA, named in upper case.
    v, f = read_off(os.path.join(DATA, "cow.off"))
    write_image(os.path.join(work, "cow.tga"), tex)
    write_obj(os.path.join(work, "cow.obj"), v, f, planar_uv(v), [("hide", f)])
    with open(os.path.join(work, "cow.mtl"), "w") as m:
        m.write("newmtl hide\nKd 0.8 0.8 0.8\nmap_Kd COW.TGA\n")
    out.append(("cow", "OBJ, TGA texture named COW.TGA", "cow.obj"))
    # triceratops: BMP.
    v, f = read_off(os.path.join(DATA, "triceratops.off"))
    write_image(os.path.join(work, "skin.bmp"), tex[:, ::-1])
    write_obj(os.path.join(work, "triceratops.obj"), v, f, planar_uv(v), [("skin", f)])
    with open(os.path.join(work, "triceratops.mtl"), "w") as m:
        m.write("newmtl skin\nKd 1 1 1\nmap_Kd skin.bmp\n")
    out.append(("triceratops", "OBJ, BMP texture", "triceratops.obj"))
    # elephant: a textured front half, a plain blue back half.
    v, f = read_off(os.path.join(DATA, "elephant.off"))
    axis = np.argmax(v.max(0) - v.min(0))
    front = v[f].mean(1)[:, axis] > np.median(v[:, axis])
    write_image(os.path.join(work, "trunk.png"), tex)
    write_obj(os.path.join(work, "elephant.obj"), v, f, planar_uv(v),
              [("trunk", f[front]), ("back", f[~front])])
    with open(os.path.join(work, "elephant.mtl"), "w") as m:
        m.write("newmtl trunk\nKd 1 1 1\nmap_Kd trunk.png\nnewmtl back\nKd 0.05 0.2 0.8\n")
    out.append(("elephant", "OBJ, two materials: PNG texture and plain Kd", "elephant.obj"))
    # dragon: glTF, two meshes and materials.
    v, f = read_off(os.path.join(DATA, "ChineseDragon-10kv.off"))
    axis = np.argmax(v.max(0) - v.min(0))
    head = v[f].mean(1)[:, axis] > np.median(v[:, axis])
    import cv2
    ok, png = cv2.imencode(".png", tex[:, :, ::-1].copy())
    meshes = []
    for sel, mat in ((head, {"name": "scales", "pbrMetallicRoughness": {
            "baseColorTexture": {"index": 0}, "baseColorFactor": [1, 0.9, 0.9, 1]}}),
                     (~head, {"name": "tail", "pbrMetallicRoughness": {
                         "baseColorFactor": [0.7, 0.05, 0.03, 1]}})):
        used = np.unique(f[sel])
        remap = -np.ones(len(v), int)
        remap[used] = np.arange(len(used))
        sub_v = v[used]
        uv = planar_uv(v)[used] if "baseColorTexture" in mat["pbrMetallicRoughness"] else None
        meshes.append((sub_v, remap[f[sel]], uv, mat))
    write_gltf(os.path.join(work, "dragon.gltf"), meshes, png.tobytes())
    out.append(("ChineseDragon-10kv", "glTF, two meshes: embedded texture x factor, base colour",
                "dragon.gltf"))
    # dino: PLY vertex colours, a gradient along its length.
    v, f = read_off(os.path.join(DATA, "dino.off"))
    axis = np.argmax(v.max(0) - v.min(0))
    t = (v[:, axis] - v[:, axis].min()) / np.ptp(v[:, axis])
    rgb = np.stack([40 + 200 * t, 200 - 120 * t, 60 + 0 * t], 1).astype(np.uint8)
    write_ply(os.path.join(work, "dino.ply"), v, f, rgb)
    out.append(("dino", "PLY, vertex colours", "dino.ply"))
    return [(n, kind, os.path.join(work, p)) for n, kind, p in out]


def hsv(rgb_linear):
    """HSV of the sRGB encoding of a linear colour scaled to its brightest channel."""
    c = np.array(rgb_linear, float)
    c = c / max(c.max(), 1e-12)
    s = np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)
    return colorsys.rgb_to_hsv(*s)


def one(lp, work, name, kind, path):
    base = os.path.join(work, name)
    info = json.loads(run([lp, "info", path, "--json"]).stdout)
    run([lp, "plan", path, "--size", "200", "--view", "three-quarter", "--out",
         base + "_plan.json"])
    run([lp, "plan", path, "--size", "200", "--out", base + "_plain.json"])
    photos = {}
    for label, plan, extra in (("oled", "_plan", ["--contrast", "1000000"]),
                               ("ipad", "_plan", []),
                               ("plain", "_plain", ["--contrast", "1000000"])):
        png = base + "_" + label + ".png"
        photos[label] = json.loads(run([lp, "preview", base + plan + ".json", "--color",
                                        "texture", "--image-size", "640x480", "--out", png,
                                        "--json"] + extra).stdout)
        photos[label]["png"] = png
    surface = info["mean_surface_color"]
    h, s, _ = hsv(surface)
    return {
        "model": name, "colours": kind, "warnings": info["warnings"],
        "materials": len(info["materials"]), "textures": len(info["texture_sizes"]),
        "vertex_colors": info["has_vertex_colors"],
        "surface_rgb": surface, "surface_hue_deg": h * 360, "surface_saturation": s,
        "oled_hue_error_deg": photos["oled"]["colour"]["hue_error_deg"],
        "oled_saturation_ratio": photos["oled"]["colour"]["saturation_ratio"],
        "ipad_hue_error_deg": photos["ipad"]["colour"]["hue_error_deg"],
        "ipad_saturation_ratio": photos["ipad"]["colour"]["saturation_ratio"],
        "plain_hue_error_deg": photos["plain"]["colour"]["hue_error_deg"],
        "plain_saturation_ratio": photos["plain"]["colour"]["saturation_ratio"],
        "received_cv": photos["oled"]["received_cv"],
        "plain_received_cv": photos["plain"]["received_cv"],
        "oled_iou": photos["oled"]["silhouette_iou"],
        "png": photos["oled"]["png"],
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("lightpaint")
    ap.add_argument("--out", default="out/colour_figures.json")
    ap.add_argument("--images", default="")
    a = ap.parse_args()
    lp = os.path.abspath(a.lightpaint)
    with tempfile.TemporaryDirectory() as work:
        todo = make_models(work)
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            rows = list(pool.map(lambda m: one(lp, work, *m), todo))
        if a.images:
            import cv2
            os.makedirs(a.images, exist_ok=True)
            ims = [cv2.imread(r["png"]) for r in rows]
            cv2.imwrite(os.path.join(a.images, "colours.png"),
                        np.vstack([np.hstack(ims[:3]),
                                   np.hstack(ims[3:] + [np.zeros_like(ims[0])] * (6 - len(ims)))]))
    for r in rows:
        del r["png"]
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(rows, f, indent=2)
    print("| model | colours | surface mean (sRGB), hue, saturation | OLED: hue off, saturation "
          "kept (received CV) | iPad LCD: hue off, saturation kept | not planned for the camera, "
          "OLED: hue off, saturation kept (received CV) |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        srgb = [round(255 * (12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055))
                for c in r["surface_rgb"]]
        print("| %s | %s | %d,%d,%d, %.0f°, %.2f | %.1f°, %.2f (%.2f) | %.1f°, %.2f | "
              "%.1f°, %.2f (%.2f) |" % (
                  r["model"], r["colours"], *srgb, r["surface_hue_deg"], r["surface_saturation"],
                  r["oled_hue_error_deg"], r["oled_saturation_ratio"], r["received_cv"],
                  r["ipad_hue_error_deg"], r["ipad_saturation_ratio"], r["plain_hue_error_deg"],
                  r["plain_saturation_ratio"], r["plain_received_cv"]))


if __name__ == "__main__":
    main()
