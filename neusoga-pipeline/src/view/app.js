// neusoga view: the model's field G and F = 0 drawn live by a WebGL 2 shader of its closed form
// (the GLSL the server generates for the kernel, the edges in a float texture), the control
// polygons on a 2-D canvas above it. Served from the binary; fetches nothing from elsewhere.

const $ = (id) => document.getElementById(id);
const EDGE_ROW = 64; // texels per row of the edge texture
const PICK_PX = 8; // screen distance that picks a vertex

const state = {
  model: null, // model.json as parsed
  visible: [], // per part
  undo: [],
  redo: [],
  drag: null, // {part, ring, index}
  selected: null,
  scale: 1,
  width: 0,
  height: 0,
  dirty: true,
};

let gl, fieldProgram, probeProgram, edgeTexture, edgeCount = 0;

const status = (text, error = false) => {
  $('status').textContent = text;
  $('status').className = error ? 'error' : '';
};

// ---- the model ----

const snapshot = () => JSON.stringify(state.model);

function edit(change) {
  state.undo.push(snapshot());
  state.redo = [];
  change();
  changed();
}

function restore(from, to) {
  if (!from.length) return;
  to.push(snapshot());
  state.model = JSON.parse(from.pop());
  changed();
}

function changed() {
  uploadEdges();
  state.dirty = true;
  $('radius').value = state.model.kernel.radius;
  $('radius-value').textContent = state.model.kernel.radius.toFixed(2);
}

function rings() {
  const out = [];
  state.model.parts.forEach((part, p) => {
    if (!state.visible[p]) return;
    part.rings.forEach((ring, r) => out.push({ p, r, ring }));
  });
  return out;
}

// ---- WebGL ----

function compile(type, src) {
  const s = gl.createShader(type);
  gl.shaderSource(s, src);
  gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error('shader: ' + gl.getShaderInfoLog(s));
  return s;
}

function program(fragment) {
  const p = gl.createProgram();
  gl.attachShader(p, compile(gl.VERTEX_SHADER, '#version 300 es\nvoid main() { vec2 v = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)); gl_Position = vec4(v * 2.0 - 1.0, 0.0, 1.0); }'));
  gl.attachShader(p, compile(gl.FRAGMENT_SHADER, fragment));
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error('link: ' + gl.getProgramInfoLog(p));
  return p;
}

const HEADER = '#version 300 es\nprecision highp float;\nprecision highp int;\nprecision highp sampler2D;\n';

const FIELD_MAIN = `
uniform float u_scale;
uniform float u_height;
out vec4 color;
void main() {
  vec2 p = vec2(gl_FragCoord.x, u_height - gl_FragCoord.y) / u_scale;
  float g = neusoga_value(p);
  float w = max(fwidth(g), 1e-6);
  vec3 heat = mix(vec3(0.15, 0.35, 0.85), vec3(0.95, 0.35, 0.1), clamp(g, 0.0, 1.0));
  float line = 1.0 - smoothstep(0.5 * w, 1.5 * w, abs(g - 0.5));
  float alpha = 0.08 + 0.5 * clamp(g, 0.0, 1.0);
  color = vec4(mix(heat, vec3(0.0), line), max(alpha, line));
}`;

const PROBE_MAIN = `
uniform sampler2D u_points;
out vec4 result;
void main() {
  vec2 p = texelFetch(u_points, ivec2(gl_FragCoord.xy), 0).xy;
  result = vec4(neusoga_value(p), neusoga_gradient(p), 1.0);
}`;

async function loadShader() {
  const k = state.model.kernel;
  const r = await fetch(`/api/shader?degree=${k.degree}&radius=${k.radius}`);
  if (!r.ok) throw new Error((await r.json()).error);
  const src = await r.text();
  fieldProgram = program(HEADER + src + FIELD_MAIN);
  probeProgram = program(HEADER + src + PROBE_MAIN);
  state.dirty = true;
}

function floatTexture(data, w, h) {
  const t = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, t);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, w, h, 0, gl.RGBA, gl.FLOAT, data);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  return t;
}

function uploadEdges() {
  const edges = [];
  for (const { ring } of rings()) {
    for (let i = 0; i < ring.length; i++) {
      const a = ring[i], b = ring[(i + 1) % ring.length];
      edges.push(a[0], a[1], b[0], b[1]);
    }
  }
  edgeCount = edges.length / 4;
  const rows = Math.max(1, Math.ceil(edgeCount / EDGE_ROW));
  const data = new Float32Array(EDGE_ROW * rows * 4);
  data.set(edges);
  if (edgeTexture) gl.deleteTexture(edgeTexture);
  gl.activeTexture(gl.TEXTURE1);
  edgeTexture = floatTexture(data, EDGE_ROW, rows);
  gl.activeTexture(gl.TEXTURE0);
}

function bindModel(p) {
  gl.useProgram(p);
  gl.uniform1i(gl.getUniformLocation(p, 'neusoga_edge_texture'), 1);
  gl.uniform1i(gl.getUniformLocation(p, 'neusoga_edge_count'), edgeCount);
}

function drawField() {
  const c = $('field');
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  gl.viewport(0, 0, c.width, c.height);
  gl.clearColor(0, 0, 0, 0);
  gl.clear(gl.COLOR_BUFFER_BIT);
  bindModel(fieldProgram);
  gl.uniform1f(gl.getUniformLocation(fieldProgram, 'u_scale'), state.scale);
  gl.uniform1f(gl.getUniformLocation(fieldProgram, 'u_height'), c.height);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
}

// G and its gradient by the shader at model points [[x, y], …]: [[g, gx, gy], …]
function fieldAt(points) {
  const side = Math.max(1, Math.ceil(Math.sqrt(points.length)));
  const data = new Float32Array(side * side * 4);
  points.forEach(([x, y], i) => { data[4 * i] = x; data[4 * i + 1] = y; });
  const pts = floatTexture(data, side, side);
  const target = floatTexture(null, side, side);
  const fb = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, target, 0);
  gl.viewport(0, 0, side, side);
  bindModel(probeProgram);
  gl.activeTexture(gl.TEXTURE0);
  gl.bindTexture(gl.TEXTURE_2D, pts);
  gl.uniform1i(gl.getUniformLocation(probeProgram, 'u_points'), 0);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  const px = new Float32Array(side * side * 4);
  gl.readPixels(0, 0, side, side, gl.RGBA, gl.FLOAT, px);
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  [fb].forEach((f) => gl.deleteFramebuffer(f));
  [pts, target].forEach((t) => gl.deleteTexture(t));
  return points.map((_, i) => [px[4 * i], px[4 * i + 1], px[4 * i + 2]]);
}

// ---- the overlay ----

function drawOverlay() {
  const c = $('overlay');
  const g = c.getContext('2d');
  g.clearRect(0, 0, c.width, c.height);
  const s = state.scale;
  for (const { p, r, ring } of rings()) {
    g.beginPath();
    ring.forEach(([x, y], i) => (i ? g.lineTo(x * s, y * s) : g.moveTo(x * s, y * s)));
    g.closePath();
    g.strokeStyle = 'rgba(0, 120, 60, 0.9)';
    g.lineWidth = 1;
    g.stroke();
    ring.forEach(([x, y], i) => {
      const sel = state.selected && state.selected.part === p && state.selected.ring === r && state.selected.index === i;
      g.fillStyle = sel ? '#d00' : '#063';
      g.fillRect(x * s - 2.5, y * s - 2.5, 5, 5);
    });
  }
}

function frame() {
  if (state.dirty && fieldProgram) {
    state.dirty = false;
    drawField();
    drawOverlay();
  }
  requestAnimationFrame(frame);
}

// ---- interaction ----

function modelPoint(ev) {
  const b = $('overlay').getBoundingClientRect();
  return [(ev.clientX - b.left) / state.scale, (ev.clientY - b.top) / state.scale];
}

function pick([x, y]) {
  let best = null, bestD = PICK_PX / state.scale;
  for (const { p, r, ring } of rings()) {
    ring.forEach(([vx, vy], i) => {
      const d = Math.hypot(vx - x, vy - y);
      if (d < bestD) { bestD = d; best = { part: p, ring: r, index: i }; }
    });
  }
  return best;
}

function nearestEdge([x, y]) {
  let best = null, bestD = PICK_PX / state.scale;
  for (const { p, r, ring } of rings()) {
    for (let i = 0; i < ring.length; i++) {
      const a = ring[i], b = ring[(i + 1) % ring.length];
      const ex = b[0] - a[0], ey = b[1] - a[1], ee = ex * ex + ey * ey;
      const t = ee > 0 ? Math.min(1, Math.max(0, ((x - a[0]) * ex + (y - a[1]) * ey) / ee)) : 0;
      const q = [a[0] + t * ex, a[1] + t * ey];
      const d = Math.hypot(q[0] - x, q[1] - y);
      if (d < bestD) { bestD = d; best = { part: p, ring: r, index: i + 1, point: q }; }
    }
  }
  return best;
}

const vertexOf = (v) => state.model.parts[v.part].rings[v.ring];

function remove(v) {
  if (vertexOf(v).length <= 3) { status('a ring keeps at least 3 vertices', true); return; }
  edit(() => vertexOf(v).splice(v.index, 1));
  state.selected = null;
}

function wire() {
  const o = $('overlay');
  o.addEventListener('pointerdown', (ev) => {
    if (ev.button !== 0) return;
    const v = pick(modelPoint(ev));
    state.selected = v;
    state.dirty = true;
    if (!v) return;
    state.undo.push(snapshot());
    state.redo = [];
    state.drag = v;
    o.setPointerCapture(ev.pointerId);
  });
  o.addEventListener('pointermove', (ev) => {
    if (!state.drag) return;
    vertexOf(state.drag)[state.drag.index] = modelPoint(ev);
    changed();
  });
  const end = () => { state.drag = null; };
  o.addEventListener('pointerup', end);
  o.addEventListener('pointercancel', end);
  o.addEventListener('dblclick', (ev) => {
    const e = nearestEdge(modelPoint(ev));
    if (e) edit(() => vertexOf(e).splice(e.index, 0, e.point));
  });
  o.addEventListener('contextmenu', (ev) => {
    ev.preventDefault();
    const v = pick(modelPoint(ev));
    if (v) remove(v);
  });
  window.addEventListener('keydown', (ev) => {
    const mod = ev.ctrlKey || ev.metaKey;
    if (mod && ev.key === 'z') { ev.preventDefault(); restore(state.undo, state.redo); }
    else if (mod && (ev.key === 'y' || (ev.shiftKey && ev.key === 'Z'))) { ev.preventDefault(); restore(state.redo, state.undo); }
    else if (mod && ev.key === 's') { ev.preventDefault(); save(); }
    else if ((ev.key === 'Delete' || ev.key === 'Backspace') && state.selected) remove(state.selected);
  });
  $('undo').onclick = () => restore(state.undo, state.redo);
  $('redo').onclick = () => restore(state.redo, state.undo);
  $('save').onclick = () => save();
  $('radius').addEventListener('change', async () => {
    const radius = Number($('radius').value);
    const k = state.model.kernel;
    edit(() => { k.radius = radius; k.h = (2 * radius) / (k.degree + 1); });
    try { await loadShader(); } catch (e) { status(e.message, true); }
  });
}

function partToggles() {
  const box = $('parts');
  box.textContent = '';
  state.model.parts.forEach((part, p) => {
    const l = document.createElement('label');
    const c = document.createElement('input');
    c.type = 'checkbox';
    c.checked = state.visible[p];
    c.onchange = () => { state.visible[p] = c.checked; changed(); };
    l.append(c, ` part ${part.id}`);
    box.append(l);
  });
}

// ---- report and save ----

function showReport(rows) {
  const t = $('report');
  t.textContent = '';
  for (const [k, v] of rows) {
    const tr = t.insertRow();
    tr.insertCell().textContent = k;
    tr.insertCell().textContent = v;
  }
}

const fmt = (v) => (typeof v === 'number' ? (Number.isInteger(v) ? String(v) : v.toFixed(4)) : String(v));

function reportRows(r) {
  const b = (x) => `${x.b0}/${x.b1}`;
  return [
    ['IoU', fmt(r.iou)], ['Hausdorff px', fmt(r.hausdorff)], ['mean distance px', fmt(r.mean_distance)],
    ['Betti observation', b(r.betti_observation)], ['Betti model', b(r.betti_model)],
    ['control points', fmt(r.control_points)], ['parts', fmt(r.parts)],
  ];
}

function metricRows(m) {
  return [
    ['IoU', fmt(m.iou)], ['Hausdorff px', fmt(m.hausdorff)], ['mean distance px', fmt(m.mean_distance)],
    ['Betti observation', m.betti_observation.join('/')], ['Betti model', m.betti_model.join('/')],
    ['control points', fmt(m.control_points)],
  ];
}

async function save() {
  const done = (async () => {
    const r = await fetch('/api/save', { method: 'POST', body: JSON.stringify(state.model) });
    const reply = await r.json();
    if (!r.ok) { status(reply.error, true); return reply; }
    status('saved ' + reply.saved);
    if (reply.metrics) showReport(metricRows(reply.metrics));
    return reply;
  })();
  window.neusoga.lastSave = done;
  return done;
}

// ---- start ----

async function start() {
  state.model = await (await fetch('/api/model')).json();
  state.visible = state.model.parts.map(() => true);
  const size = state.model.image || boundsSize(state.model);
  state.width = size.width;
  state.height = size.height;
  state.scale = Math.min(4, 900 / state.width, 700 / state.height);
  const w = Math.round(state.width * state.scale), h = Math.round(state.height * state.scale);
  for (const id of ['field', 'overlay']) { $(id).width = w; $(id).height = h; }
  $('stage').style.width = w + 'px';
  $('stage').style.height = h + 'px';
  const obs = $('observation');
  obs.width = w;
  obs.height = h;
  const r = await fetch('/api/observation.png');
  if (r.ok) obs.src = URL.createObjectURL(await r.blob());
  gl = $('field').getContext('webgl2', { premultipliedAlpha: false, preserveDrawingBuffer: true });
  if (!gl) throw new Error('this browser has no WebGL 2');
  if (!gl.getExtension('EXT_color_buffer_float')) throw new Error('no EXT_color_buffer_float');
  gl.enable(gl.BLEND);
  gl.blendFunc(gl.ONE, gl.ZERO);
  changed();
  await loadShader();
  partToggles();
  wire();
  const rep = await fetch('/api/report');
  if (rep.ok) showReport(reportRows(await rep.json()));
  requestAnimationFrame(frame);
  drawField();
  drawOverlay();
  status('ready');
}

function boundsSize(model) {
  let w = 1, h = 1;
  for (const p of model.parts) for (const r of p.rings) for (const [x, y] of r) { w = Math.max(w, x); h = Math.max(h, y); }
  return { width: Math.ceil(w + 8), height: Math.ceil(h + 8) };
}

// hooks for tests and scripts: the state, the shader's G at model points, vertex positions
window.neusoga = {
  state,
  fieldAt,
  vertexClient(part, ring, index) {
    const [x, y] = state.model.parts[part].rings[ring][index];
    const b = $('overlay').getBoundingClientRect();
    return { x: b.left + x * state.scale, y: b.top + y * state.scale };
  },
  // the displayed field canvas at model point (x, y): [r, g, b, a]
  pixelAt(x, y) {
    const px = new Uint8Array(4);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.readPixels(Math.floor(x * state.scale), Math.floor($('field').height - y * state.scale), 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    return Array.from(px);
  },
  // milliseconds per redraw after an edit (edges uploaded, field drawn, a pixel read back so
  // that the GPU has finished), over n
  frameMs(n = 10) {
    const px = new Uint8Array(4);
    const t = performance.now();
    for (let i = 0; i < n; i++) {
      uploadEdges();
      drawField();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    }
    return (performance.now() - t) / n;
  },
  lastSave: null,
  ready: start().catch((e) => { status(e.message, true); throw e; }),
};
