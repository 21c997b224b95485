// lightpaint's frame message (src/live/wire.cpp, docs/live.md) decoded and drawn on a 2D canvas.
// Shared by the display page and the operator page's thumbnail.
"use strict";
function lpDecode(buf) {
  const v = new DataView(buf);
  if (buf.byteLength < 52 || v.getUint32(0, true) !== 0x3146504c) throw new Error("not a lightpaint frame");
  const f = {
    seq: v.getUint32(4, true), lit: (v.getUint8(8) & 1) !== 0, perPoint: (v.getUint8(8) & 2) !== 0,
    rgb: [v.getUint8(9), v.getUint8(10), v.getUint8(11)],
    poseMs: v.getFloat64(12, true), readyMs: v.getFloat64(20, true),
    width: v.getUint16(28, true), height: v.getUint16(30, true), lineWidth: v.getFloat32(32, true),
  };
  const nl = v.getUint32(36, true), np = v.getUint32(40, true);
  const ng = v.getUint32(44, true), ngp = v.getUint32(48, true);
  let o = 52;
  f.lines = new Uint32Array(nl);
  for (let k = 0; k < nl; k++, o += 4) f.lines[k] = v.getUint32(o, true);
  f.points = new Int16Array(buf.slice(o, o + 4 * np)); o += 4 * np;   // eighths of a pixel
  f.colours = f.perPoint ? new Uint8Array(buf.slice(o, o + 3 * np)) : null;
  if (f.perPoint) o += 3 * np;
  f.polygons = new Uint8Array(buf.slice(o, o + 4 * ng)); o += 4 * ng;  // count, r, g, b
  f.polygonPoints = new Int16Array(buf.slice(o, o + 4 * ngp));
  return f;
}

// Draws the frame on black, scaled to fit the canvas (1:1 on the display it was made for).
function lpDraw(ctx, f, cw, ch) {
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.globalCompositeOperation = "source-over";
  ctx.fillStyle = "#000";
  ctx.fillRect(0, 0, cw, ch);
  if (!f || !f.lit || !f.width) return;
  const s = Math.min(cw / f.width, ch / f.height);
  ctx.setTransform(s / 8, 0, 0, s / 8, (cw - f.width * s) / 2, (ch - f.height * s) / 2);
  // Where light overlaps (round joins, a segment's neighbour) the brighter wins, as in render().
  ctx.globalCompositeOperation = "lighten";
  const css = (r, g, b) => "rgb(" + r + "," + g + "," + b + ")";
  let at = 0;
  for (let k = 0; k < f.polygons.length / 4; k++) {
    const n = f.polygons[4 * k];
    ctx.fillStyle = css(f.polygons[4 * k + 1], f.polygons[4 * k + 2], f.polygons[4 * k + 3]);
    ctx.beginPath();
    for (let i = 0; i < n; i++, at++) {
      const x = f.polygonPoints[2 * at], y = f.polygonPoints[2 * at + 1];
      if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
    }
    ctx.closePath();
    ctx.fill();
  }
  ctx.lineWidth = f.lineWidth * 8;
  ctx.lineJoin = "round";
  ctx.lineCap = "round";
  const p = f.points;
  let begin = 0;
  if (!f.perPoint) {
    ctx.strokeStyle = css(f.rgb[0], f.rgb[1], f.rgb[2]);
    ctx.beginPath();
    for (let k = 0; k < f.lines.length; k++) {
      const n = f.lines[k] & 0x7fffffff, closed = (f.lines[k] & 0x80000000) !== 0;
      ctx.moveTo(p[2 * begin], p[2 * begin + 1]);
      if (n === 1) ctx.lineTo(p[2 * begin], p[2 * begin + 1]);
      for (let i = 1; i < n; i++) ctx.lineTo(p[2 * (begin + i)], p[2 * (begin + i) + 1]);
      if (closed) ctx.closePath();
      begin += n;
    }
    ctx.stroke();
    return;
  }
  // A colour per point: each segment in its first point's colour, runs of one colour together.
  const c = f.colours;
  for (let k = 0; k < f.lines.length; k++) {
    const n = f.lines[k] & 0x7fffffff, closed = (f.lines[k] & 0x80000000) !== 0;
    const segments = closed ? n : n - 1;
    let colour = -1;
    for (let i = 0; i < Math.max(segments, 1); i++) {
      const a = begin + i, b = begin + ((i + 1) % n);
      const key = (c[3 * a] << 16) | (c[3 * a + 1] << 8) | c[3 * a + 2];
      if (key !== colour) {
        if (colour >= 0) ctx.stroke();
        colour = key;
        ctx.strokeStyle = css(c[3 * a], c[3 * a + 1], c[3 * a + 2]);
        ctx.beginPath();
        ctx.moveTo(p[2 * a], p[2 * a + 1]);
      }
      ctx.lineTo(p[2 * b], p[2 * b + 1]);
    }
    if (colour >= 0) ctx.stroke();
    begin += n;
  }
}
