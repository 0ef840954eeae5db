'use strict';
// The skeleton in 3D on a 2D canvas: an orbiting perspective camera of our
// own (no WebGL, no library), a ground grid, bones as lines. World space is
// the KP form: metres, z up.

// The bones of the 17 KP joints (engine/motion/joints.h order): pelvis,
// hips, knees, feet; neck, shoulders, head, elbows, wrists; eyes.
const BONES = [[0, 1], [0, 2], [1, 3], [2, 4], [3, 5], [4, 6], [0, 7], [7, 8], [7, 9], [7, 10],
  [8, 11], [9, 12], [11, 13], [12, 14], [10, 15], [10, 16]];
const NEAR = 0.05;  // metres in front of the camera below which nothing is drawn
const FOV = 45 * Math.PI / 180;

// Bounds of a motion's present joints over all its frames.
function motionBounds(joints, present, frames) {
  const b = { min: [Infinity, Infinity, Infinity], max: [-Infinity, -Infinity, -Infinity] };
  for (let f = 0; f < frames; ++f) {
    for (let j = 0; j < 17; ++j) {
      if (!present[j]) continue;
      for (let a = 0; a < 3; ++a) {
        const v = joints[(f * 17 + j) * 3 + a];
        if (v < b.min[a]) b.min[a] = v;
        if (v > b.max[a]) b.max[a] = v;
      }
    }
  }
  if (!(b.min[0] <= b.max[0])) return { min: [-1, -1, 0], max: [1, 1, 1.8] };
  return b;
}

function unionBounds(a, b) {
  return { min: a.min.map((v, i) => Math.min(v, b.min[i])), max: a.max.map((v, i) => Math.max(v, b.max[i])) };
}

function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
function normalize(a) { const n = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / n, a[1] / n, a[2] / n]; }

// The camera: orbiting `target` at yaw (about z) and pitch (above the
// ground), `distance` away; project() maps a world point to canvas pixels.
function makeCamera(target, yaw, pitch, distance, width, height) {
  const eye = [target[0] + distance * Math.cos(pitch) * Math.cos(yaw),
    target[1] + distance * Math.cos(pitch) * Math.sin(yaw),
    target[2] + distance * Math.sin(pitch)];
  const forward = normalize(sub(target, eye));
  const right = normalize(cross(forward, [0, 0, 1]));
  const up = cross(right, forward);
  const focal = 0.5 * height / Math.tan(FOV / 2);
  const toCamera = (p) => { const d = sub(p, eye); return [dot(d, right), dot(d, up), dot(d, forward)]; };
  const toScreen = (c) => [width / 2 + focal * c[0] / c[2], height / 2 - focal * c[1] / c[2]];
  return {
    project(p) { const c = toCamera(p); return c[2] < NEAR ? null : toScreen(c); },
    // A segment cut at the near plane, so that grid lines passing behind
    // the camera are drawn up to it.
    segment(p, q) {
      let a = toCamera(p), b = toCamera(q);
      if (a[2] < NEAR && b[2] < NEAR) return null;
      if (a[2] < NEAR || b[2] < NEAR) {
        const t = (NEAR - a[2]) / (b[2] - a[2]);
        const m = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), NEAR];
        if (a[2] < NEAR) a = m; else b = m;
      }
      return [toScreen(a), toScreen(b)];
    },
  };
}

// Grid lines every half metre on the floor (the lowest joint height) around
// `bounds`, a metre beyond it.
function drawGrid(ctx, camera, bounds) {
  const step = 0.5, floor = bounds.min[2];
  const x0 = Math.floor((bounds.min[0] - 1) / step) * step, x1 = Math.ceil((bounds.max[0] + 1) / step) * step;
  const y0 = Math.floor((bounds.min[1] - 1) / step) * step, y1 = Math.ceil((bounds.max[1] + 1) / step) * step;
  ctx.lineWidth = 1;
  const line = (p, q, strong) => {
    const s = camera.segment(p, q);
    if (!s) return;
    ctx.strokeStyle = strong ? '#b8b8b8' : '#dedede';
    ctx.beginPath();
    ctx.moveTo(s[0][0], s[0][1]);
    ctx.lineTo(s[1][0], s[1][1]);
    ctx.stroke();
  };
  for (let x = x0; x <= x1 + 1e-9; x += step) line([x, y0, floor], [x, y1, floor], Math.abs(x % 1) < 1e-6);
  for (let y = y0; y <= y1 + 1e-9; y += step) line([x0, y, floor], [x1, y, floor], Math.abs(y % 1) < 1e-6);
}

// One frame of a skeleton moved by `offset`, in `color`; returns the
// projected positions of its present joints (for the page's test mode).
function drawSkeleton(ctx, camera, joints, present, frame, offset, color) {
  const point = (j) => {
    const i = (frame * 17 + j) * 3;
    return camera.project([joints[i] + offset[0], joints[i + 1] + offset[1], joints[i + 2] + offset[2]]);
  };
  const screen = [];
  for (let j = 0; j < 17; ++j) screen.push(present[j] ? point(j) : null);
  ctx.strokeStyle = color;
  ctx.fillStyle = color;
  ctx.lineWidth = 4;
  ctx.lineCap = 'round';
  for (const [a, b] of BONES) {
    if (!screen[a] || !screen[b]) continue;
    ctx.beginPath();
    ctx.moveTo(screen[a][0], screen[a][1]);
    ctx.lineTo(screen[b][0], screen[b][1]);
    ctx.stroke();
  }
  for (let j = 0; j < 17; ++j) {
    if (!screen[j]) continue;
    ctx.beginPath();
    ctx.arc(screen[j][0], screen[j][1], j === 10 ? 6 : 4, 0, 2 * Math.PI);
    ctx.fill();
  }
  return screen.map((s, j) => (s ? { joint: j, x: s[0], y: s[1], color } : null)).filter((s) => s);
}
