'use strict';
// The KP timeline under the scene, as `kpe describe --svg` draws it: rows
// grouped by phrase type, frames as columns, +1 and -1 in two colours, 0
// blank, rows labelled with their +1 text; with a compared motion each row
// holds both (the first above), and the frames where their classes differ
// are marked in red under them.

const TIMELINE = { label: 300, header: 16, row: 11, compareRow: 15, margin: 10, axis: 22,
  positive: '#1f6fb4', negative: '#e8762b', differ: '#d62728', empty: '#f4f4f4' };

// Rows of `motion` without the hidden types: [{type, count} | {column, top,
// height}], with their tops in canvas pixels.
function timelineLayout(motion, hidden, phrases, compared, availableWidth) {
  const frames = motion.shownFrames;
  const rowHeight = compared ? TIMELINE.compareRow : TIMELINE.row;
  const entries = [];
  let y = 4;
  for (const group of motion.rows) {
    if (hidden.has(group.type)) continue;
    entries.push({ type: group.type, count: group.columns.length, top: y, height: TIMELINE.header });
    y += TIMELINE.header;
    for (const column of group.columns) {
      const differs = compared && motion.diff[String(column)] !== undefined;
      entries.push({ column, phrase: phrases[String(column)], differs, top: y, height: rowHeight });
      y += rowHeight;
    }
  }
  // At most 8 pixels a frame, at least 1 (scrolled sideways) unless the
  // canvas would pass what browsers draw: 30,000 pixels a side, 16 M pixels
  // in all (64 MB), then less (a long sequence with many rows).
  const height = y + TIMELINE.axis;
  const widest = Math.min(30000, 16e6 / height) - TIMELINE.label - TIMELINE.margin;
  const cell = Math.min(8, Math.max(availableWidth / frames, 1), widest / frames);
  return { cell, entries, rowsBottom: y, width: Math.ceil(TIMELINE.label + cell * frames + TIMELINE.margin),
    height: Math.ceil(height), compared };
}

function drawRuns(ctx, layout, flat, top, height) {
  for (let i = 0; i + 2 < flat.length; i += 3) {
    ctx.fillStyle = flat[i + 2] > 0 ? TIMELINE.positive : TIMELINE.negative;
    ctx.fillRect(TIMELINE.label + layout.cell * flat[i], top, layout.cell * flat[i + 1], height);
  }
}

function drawTimeline(canvas, layout, motion) {
  canvas.width = layout.width;
  canvas.height = layout.height;
  const ctx = canvas.getContext('2d');
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  const plot = layout.cell * motion.shownFrames;
  for (const e of layout.entries) {
    if (e.type !== undefined) {
      ctx.fillStyle = '#222';
      ctx.font = 'bold 11px sans-serif';
      ctx.textAlign = 'left';
      ctx.fillText(e.type + ' (' + e.count + ')', 4, e.top + 12);
      continue;
    }
    ctx.font = '9px sans-serif';
    ctx.textAlign = 'right';
    ctx.fillStyle = e.differs ? TIMELINE.differ : '#222';
    ctx.fillText((e.differs ? '\u2260 ' : '') + e.phrase.pos, TIMELINE.label - 6, e.top + e.height - 3);
    ctx.fillStyle = TIMELINE.empty;
    ctx.fillRect(TIMELINE.label, e.top, plot, e.height - 1);
    const key = String(e.column);
    if (!layout.compared) {
      drawRuns(ctx, layout, motion.runs[key] || [], e.top, e.height - 1);
      continue;
    }
    drawRuns(ctx, layout, motion.runs[key] || [], e.top, 5);
    drawRuns(ctx, layout, motion.other.runs[key] || [], e.top + 6, 5);
    const diff = motion.diff[key] || [];
    ctx.fillStyle = TIMELINE.differ;
    for (let i = 0; i + 1 < diff.length; i += 2)
      ctx.fillRect(TIMELINE.label + layout.cell * diff[i], e.top + 11, Math.max(layout.cell * diff[i + 1], 1), 3);
  }
  // The time axis: a tick a second (every 5 s past 20 s, sparser still
  // past 500 ticks), at the KP rate the timeline is drawn in.
  const seconds = motion.shownFrames / 30;
  let step = seconds > 20 ? 5 : 1;
  while (seconds / step > 500) step *= 10;
  ctx.strokeStyle = '#333';
  ctx.fillStyle = '#333';
  ctx.font = '10px sans-serif';
  ctx.textAlign = 'center';
  ctx.beginPath();
  ctx.moveTo(TIMELINE.label, layout.rowsBottom + 3);
  ctx.lineTo(TIMELINE.label + plot, layout.rowsBottom + 3);
  ctx.stroke();
  for (let s = 0; s <= seconds; s += step) {
    const x = TIMELINE.label + layout.cell * s * 30;
    ctx.fillRect(x, layout.rowsBottom, 1, 6);
    ctx.fillText(s + ' s', x, layout.rowsBottom + 17);
  }
}

// The run of `flat` covering `frame`, or null.
function runAt(flat, frame) {
  for (let i = 0; i + 2 < flat.length; i += 3)
    if (flat[i] <= frame && frame < flat[i] + flat[i + 1]) return { first: flat[i], length: flat[i + 1], sign: flat[i + 2] };
  return null;
}

// What lies under canvas point (x, y): the row, the frame and the run there
// (of the compared motion in a row's lower half), or null.
function timelineHit(layout, motion, x, y) {
  if (x < TIMELINE.label) return null;
  const frame = Math.floor((x - TIMELINE.label) / layout.cell);
  if (frame < 0 || frame >= motion.shownFrames) return null;
  const e = layout.entries.find((r) => r.column !== undefined && r.top <= y && y < r.top + r.height);
  if (!e) return { frame, row: null, run: null };
  const lower = layout.compared && y >= e.top + 6;
  const runs = (lower ? motion.other.runs : motion.runs)[String(e.column)] || [];
  return { frame, row: e, lower, run: runAt(runs, frame) };
}
