'use strict';
// The page: the data kpe embedded (#kpe-data), the sequence list, playback,
// the scene and the timeline kept at the playhead, the description of the
// current span; #test runs the page's own check (see runTest).

const data = JSON.parse(document.getElementById('kpe-data').textContent);
const KP_FPS = data.kpFps;
const COLORS = { first: '#264653', second: '#c2185b' };
const el = (id) => document.getElementById(id);
const scene = el('scene'), timelineCanvas = el('timeline-canvas'), cursor = el('cursor');

const state = { motion: 0, time: 0, frame: 0, playing: false, speed: 1, yaw: -0.9, pitch: 0.3, zoom: 1,
  layout: 'side', hidden: new Set(), timeline: null, last: null, pending: null, descriptionKey: null };

// Each motion's joints in metres, its bounds, and where the compared one
// stands beside it.
function prepare(m) {
  const joints = (list) => Float32Array.from(list, (v) => v / 1000);
  m.points = joints(m.joints);
  m.bounds = motionBounds(m.points, m.present, m.shownFrames);
  if (m.other) {
    m.other.points = joints(m.other.joints);
    m.other.bounds = motionBounds(m.other.points, m.other.present, m.other.shownFrames);
  }
}
data.motions.forEach(prepare);

function current() { return data.motions[state.motion]; }

// The compared motion's offset: beside the first along x, a metre apart.
function otherOffset(m) {
  if (!m.other || state.layout === 'overlay') return [0, 0, 0];
  return [m.bounds.max[0] - m.other.bounds.min[0] + 1, 0, 0];
}

function sceneBounds(m) {
  if (!m.other) return m.bounds;
  const o = otherOffset(m);
  return unionBounds(m.bounds, { min: m.other.bounds.min.map((v, i) => v + o[i]), max: m.other.bounds.max.map((v, i) => v + o[i]) });
}

// The camera follows the pelvis (between both pelvises when compared) at
// a distance that frames a body, so that a long walk stays large; the grid
// stays where it is, so that the travel shows.
function cameraTarget(m, b) {
  const pelvis = (points, f, o) => [points[f * 51] + o[0], points[f * 51 + 1] + o[1]];
  let p = pelvis(m.points, state.frame, [0, 0, 0]);
  let width = 0;
  if (m.other) {
    const q = pelvis(m.other.points, Math.min(state.frame, m.other.shownFrames - 1), otherOffset(m));
    width = Math.hypot(q[0] - p[0], q[1] - p[1]);
    p = [(p[0] + q[0]) / 2, (p[1] + q[1]) / 2];
  }
  return { target: [p[0], p[1], (b.min[2] + b.max[2]) / 2], extent: Math.max(2, b.max[2] - b.min[2], width + 1) };
}

function drawScene() {
  const m = current();
  const ctx = scene.getContext('2d');
  ctx.fillStyle = '#fafafa';
  ctx.fillRect(0, 0, scene.width, scene.height);
  if (!m) return [];
  const b = sceneBounds(m);
  const view = cameraTarget(m, b);
  const camera = makeCamera(view.target, state.yaw, state.pitch, 1.8 * view.extent / state.zoom, scene.width, scene.height);
  drawGrid(ctx, camera, b);
  let drawn = [];
  if (m.other) {
    const f = Math.min(state.frame, m.other.shownFrames - 1);
    drawn = drawn.concat(drawSkeleton(ctx, camera, m.other.points, m.other.present, f, otherOffset(m), COLORS.second));
  }
  return drawSkeleton(ctx, camera, m.points, m.present, state.frame, [0, 0, 0], COLORS.first).concat(drawn);
}

function frameText(m) {
  const source = Math.min(m.sourceFrames - 1, Math.floor(state.frame / KP_FPS * m.fps + 1e-6));
  return 'frame ' + source + ' / ' + m.sourceFrames + ' at ' + m.fps + ' fps \u00b7 ' + (state.frame / KP_FPS).toFixed(2) +
    ' s \u00b7 timeline frame ' + state.frame + ' / ' + m.shownFrames;
}

// The spans of `motion`'s description that hold `frame`, as a list.
function describe(box, title, motion, frame) {
  const part = document.createElement('div');
  part.className = 'motion';
  const heading = document.createElement('h3');
  heading.textContent = title;
  part.appendChild(heading);
  const spans = motion.spans.filter((s) => s.first <= frame && frame <= s.last);
  if (spans.length === 0) {
    const none = document.createElement('div');
    none.textContent = frame >= motion.describedFrames ? 'not described past frame ' + motion.describedFrames : 'no phrase run spans this frame';
    part.appendChild(none);
  }
  for (const s of spans) {
    const h = document.createElement('div');
    h.textContent = (s.first / KP_FPS).toFixed(2) + '-' + ((s.last + 1) / KP_FPS).toFixed(2) + ' s:';
    part.appendChild(h);
    const list = document.createElement('ul');
    for (const p of s.phrases) {
      const item = document.createElement('li');
      item.textContent = p.text;
      if (p.first <= frame && frame <= p.last) item.className = 'now';
      list.appendChild(item);
    }
    if (s.more > 0) {
      const more = document.createElement('li');
      more.textContent = '(and ' + s.more + ' more)';
      list.appendChild(more);
    }
    part.appendChild(list);
  }
  box.appendChild(part);
  return spans.map((s) => s.first + ':' + s.last).join(',');
}

function updateDescription(m) {
  const box = el('description');
  const key = state.motion + '|' + m.spans.filter((s) => s.first <= state.frame && state.frame <= s.last).length + '|' + state.frame;
  if (key === state.descriptionKey) return;
  state.descriptionKey = key;
  box.textContent = '';
  describe(box, m.other ? data.file : 'description', m, state.frame);
  if (m.other) describe(box, data.compareFile, m.other, Math.min(state.frame, m.other.shownFrames - 1));
}

function placeCursor() {
  if (!state.timeline) return;
  const x = TIMELINE.label + (state.frame + 0.5) * state.timeline.cell;
  cursor.style.left = x + 'px';
  cursor.style.height = state.timeline.height + 'px';
  const box = el('timeline');
  if (state.playing && (x < box.scrollLeft + TIMELINE.label || x > box.scrollLeft + box.clientWidth - 20))
    box.scrollLeft = Math.max(0, x - TIMELINE.label - 40);
}

// Everything that follows the playhead.
function render() {
  const m = current();
  if (!m) return [];
  state.frame = Math.max(0, Math.min(m.shownFrames - 1, Math.floor(state.time * KP_FPS + 1e-9)));
  el('scrub').value = String(state.frame);
  el('frame').textContent = frameText(m);
  placeCursor();
  updateDescription(m);
  return drawScene();
}

function seek(frame) {
  state.time = frame / KP_FPS;
  render();
}

// Playback on the clock: the frame is the time played, whatever the rate
// at which the browser calls back.
function tick() {
  state.pending = null;
  if (!state.playing) return;
  const now = performance.now();
  state.time += (now - state.last) / 1000 * state.speed;
  state.last = now;
  if (state.time * KP_FPS >= current().shownFrames) state.time = 0;
  render();
  schedule();
}

function schedule() {
  if (state.pending) return;
  // A timer as well as the animation frame: headless and hidden pages call
  // requestAnimationFrame back rarely, and the one that comes first wins.
  const once = () => { if (state.pending) { cancelAnimationFrame(state.pending.raf); clearTimeout(state.pending.timer); tick(); } };
  state.pending = { raf: requestAnimationFrame(once), timer: setTimeout(once, 40) };
}

function setPlaying(playing) {
  state.playing = playing;
  el('play').textContent = playing ? 'Pause' : 'Play';
  state.last = performance.now();
  if (playing) schedule();
}

function layoutTimeline() {
  const m = current();
  const width = el('timeline').clientWidth || 1200;
  state.timeline = timelineLayout(m, state.hidden, data.phrases, !!m.other, width - TIMELINE.label - TIMELINE.margin);
  drawTimeline(timelineCanvas, state.timeline, m);
  placeCursor();
}

function buildTypeFilter(m) {
  const box = el('types');
  box.textContent = '';
  for (const group of m.rows) {
    const label = document.createElement('label');
    const box2 = document.createElement('input');
    box2.type = 'checkbox';
    box2.checked = !state.hidden.has(group.type);
    box2.dataset.type = group.type;
    box2.addEventListener('change', () => {
      if (box2.checked) state.hidden.delete(group.type); else state.hidden.add(group.type);
      layoutTimeline();
    });
    label.appendChild(box2);
    label.appendChild(document.createTextNode(' ' + group.type + ' (' + group.columns.length + ')'));
    box.appendChild(label);
  }
}

function notes(m) {
  const parts = [];
  const shown = data.motions.length;
  parts.push('Showing ' + shown + ' of the file\u2019s ' + data.sequences + ' sequences' +
    (shown < data.asked ? ' (' + (data.asked - shown) + ' more asked for but past --max-frames ' + data.limits.maxFrames + ')' : '') +
    (data.asked < data.sequences ? '; choose others with --name or --max-sequences' : '') + '.');
  if (m) {
    if (m.shownFrames < m.frames) parts.push('This one: its first ' + m.shownFrames + ' of ' + m.frames + ' frames at 30 fps (--max-frames).');
    if (m.drawnFrames < m.shownFrames) parts.push('Timeline drawn up to frame ' + m.drawnFrames + ' (cell limit).');
    if (m.other) parts.push('Compared with ' + data.compareFile + ': rows marked \u2260 differ, in red where.');
  }
  parts.push('Phrases: ' + data.profile + ' profile, runs of at least ' + data.minRun + ' frames.');
  return parts.join(' ');
}

function select(index) {
  state.motion = index;
  state.descriptionKey = null;
  const m = current();
  el('title').textContent = m ? m.name : 'no sequence';
  document.title = (m ? m.name + ' \u2014 ' : '') + 'kpe view';
  el('caption').textContent = m ? m.text : '';
  el('notes').textContent = notes(m);
  for (const item of el('sequences').children) item.classList.toggle('current', Number(item.dataset.index) === index);
  if (!m) return;
  el('scrub').max = String(m.shownFrames - 1);
  el('layout-label').hidden = !m.other;
  const legend = el('legend');
  legend.textContent = '';
  const swatch = (color, text) => {
    const s = document.createElement('span');
    s.className = 'swatch';
    s.style.background = color;
    legend.appendChild(s);
    legend.appendChild(document.createTextNode(text));
  };
  swatch(COLORS.first, data.file);
  if (m.other) swatch(COLORS.second, data.compareFile);
  buildTypeFilter(m);
  state.time = 0;
  layoutTimeline();
  render();
}

function buildList() {
  const list = el('sequences');
  data.motions.forEach((m, i) => {
    const item = document.createElement('li');
    item.textContent = m.name;
    item.dataset.index = String(i);
    item.title = m.text;
    item.addEventListener('click', () => select(i));
    list.appendChild(item);
  });
  el('filter').addEventListener('input', () => {
    const wanted = el('filter').value.toLowerCase();
    for (const item of list.children) item.hidden = !item.textContent.toLowerCase().includes(wanted);
  });
}

function sizeScene() {
  const width = Math.max(320, Math.min(800, Math.floor(scene.clientWidth || 800)));
  scene.width = width;
  scene.height = Math.round(width * 0.5625);
}

function bindControls() {
  el('play').addEventListener('click', () => setPlaying(!state.playing));
  el('scrub').addEventListener('input', () => seek(Number(el('scrub').value)));
  el('speed').addEventListener('change', () => { state.speed = Number(el('speed').value); });
  el('layout').addEventListener('change', () => { state.layout = el('layout').value; render(); });
  let drag = null;
  scene.addEventListener('pointerdown', (e) => { drag = [e.clientX, e.clientY]; scene.setPointerCapture(e.pointerId); });
  scene.addEventListener('pointerup', () => { drag = null; });
  scene.addEventListener('pointermove', (e) => {
    if (!drag) return;
    state.yaw -= (e.clientX - drag[0]) * 0.01;
    state.pitch = Math.max(-0.2, Math.min(1.5, state.pitch + (e.clientY - drag[1]) * 0.01));
    drag = [e.clientX, e.clientY];
    drawScene();
  });
  scene.addEventListener('wheel', (e) => {
    e.preventDefault();
    state.zoom = Math.max(0.2, Math.min(8, state.zoom * Math.exp(-e.deltaY * 0.001)));
    drawScene();
  }, { passive: false });
  timelineCanvas.addEventListener('click', (e) => {
    const r = timelineCanvas.getBoundingClientRect();
    const hit = timelineHit(state.timeline, current(), e.clientX - r.left, e.clientY - r.top);
    if (hit) seek(hit.run ? hit.run.first : hit.frame);
  });
  timelineCanvas.addEventListener('mousemove', (e) => {
    const r = timelineCanvas.getBoundingClientRect();
    const hit = timelineHit(state.timeline, current(), e.clientX - r.left, e.clientY - r.top);
    timelineCanvas.title = hit && hit.run
      ? (hit.run.sign > 0 ? hit.row.phrase.pos : hit.row.phrase.neg) + ': frames ' + hit.run.first + '-' + (hit.run.first + hit.run.length - 1)
      : hit && hit.row ? hit.row.phrase.id : '';
  });
  document.addEventListener('keydown', (e) => {
    // Keys typed into the filter, or handled by a focused control itself
    // (space clicks a button, arrows move the scrub bar), are theirs.
    if (['INPUT', 'SELECT', 'BUTTON', 'TEXTAREA'].includes(e.target.tagName)) return;
    if (e.key === ' ') { e.preventDefault(); setPlaying(!state.playing); }
    if (e.key === 'ArrowRight') seek(state.frame + 1);
    if (e.key === 'ArrowLeft') seek(Math.max(0, state.frame - 1));
  });
  window.addEventListener('resize', () => { sizeScene(); layoutTimeline(); render(); });
}

// #test: plays, reads the playhead and the cursor twice, pauses, clicks the
// middle of a timeline run that starts elsewhere, and writes what it saw
// (with the errors, refused fetches and resources loaded, and where the
// joints were drawn) as JSON into #kpe-test, for `chromium --dump-dom`.
function runTest() {
  const out = { motions: data.motions.length, readyMs: performance.now() };
  const sample = () => ({ frame: state.frame, playing: state.playing, cursor: parseFloat(cursor.style.left) });
  out.start = sample();
  el('play').click();
  setTimeout(() => {
    out.first = sample();
    setTimeout(() => {
      out.second = sample();
      el('play').click();
      out.paused = sample();
      const layout = state.timeline, m = current();
      for (const e of layout.entries) {
        if (e.column === undefined || out.click) continue;
        const runs = m.runs[String(e.column)] || [];
        for (let i = 0; i + 2 < runs.length && !out.click; i += 3) {
          if (runs[i] === 0 || runs[i] === state.frame || runs[i + 1] < 2) continue;
          const r = timelineCanvas.getBoundingClientRect();
          const x = TIMELINE.label + layout.cell * (runs[i] + runs[i + 1] / 2), y = e.top + 2;
          const before = state.frame;
          timelineCanvas.dispatchEvent(new MouseEvent('click', { clientX: r.left + x, clientY: r.top + y, bubbles: true }));
          out.click = { phrase: e.phrase.id, column: e.column, sign: runs[i + 2], runFirst: runs[i], runLength: runs[i + 1],
            before, after: state.frame, cursor: parseFloat(cursor.style.left) };
        }
      }
      out.cell = layout.cell;
      out.label = TIMELINE.label;
      // The type filter: the first type's box unticked drops its header and rows.
      const box = document.querySelector('#types input');
      const rows = () => state.timeline.entries.filter((e) => e.column !== undefined).map((e) => e.column);
      const before = rows();
      box.click();
      out.filter = { type: box.dataset.type, before, after: rows(), height: timelineCanvas.height };
      box.click();
      window.scrollTo(0, 0);
      const place = scene.getBoundingClientRect();
      out.scene = { left: place.left + window.scrollX, top: place.top + window.scrollY, width: scene.width,
        height: scene.height, cssWidth: place.width, background: '#fafafa', color: COLORS.first, joints: drawScene() };
      if (m.other) {  // the compared motion overlaid, then back beside
        const layoutChoice = el('layout');
        layoutChoice.value = 'overlay';
        layoutChoice.dispatchEvent(new Event('change'));
        out.overlay = drawScene();
        layoutChoice.value = 'side';
        layoutChoice.dispatchEvent(new Event('change'));
      }
      out.frameText = el('frame').textContent;
      out.description = el('description').textContent;
      out.errors = window.kpeErrors;
      out.violations = window.kpeViolations;
      out.resources = performance.getEntriesByType('resource').map((r) => r.name);
      el('kpe-test').textContent = JSON.stringify(out);
    }, 600);
  }, 600);
}

buildList();
bindControls();
sizeScene();
select(0);
if (location.hash.startsWith('#test')) runTest();
