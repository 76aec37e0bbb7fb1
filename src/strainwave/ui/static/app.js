// strainwave ui: the page.  The form is generated from /api/spec (the field spec); every edit
// sends the form values to /api/design, which answers with the loader's error (shown next to its
// field; nothing is computed) or the design's table, backlash curves and checks.  The design
// lives in the URL (?s=TOKEN); long jobs (bundle, solids) are polled by id and can be cancelled.
import * as THREE from './vendor/three.bundle.min.js';

const Plotly = window.Plotly;
const $ = (sel, root = document) => root.querySelector(sel);
const el = (tag, attrs = {}, ...kids) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'text') e.textContent = v;
    else if (k === 'dataset') Object.assign(e.dataset, v);
    else if (v !== null && v !== undefined && v !== false) e.setAttribute(k, v === true ? '' : v);
  }
  for (const k of kids) if (k) e.append(k);
  return e;
};

// state of this page (window.strainwave for the tests); nothing of it lives on the server
const S = window.strainwave = {
  spec: null, values: {}, applicable: [], seq: 0, designs: 0, result: null, token: null,
  status: 'loading', error: null, lastLatencyMs: null, latencies: [], editTime: null,
  scene: { meshes: 0, triangles: 0 }, job: null, checksFor: 0, snapshot: null, load: null,
  loadGiven: new Set(),
};

async function api(path, opts = {}) {
  const init = { ...opts };
  if (opts.json !== undefined) {
    init.method = opts.method || 'POST';
    init.headers = { 'Content-Type': 'application/json' };
    init.body = JSON.stringify(opts.json);
    delete init.json;
  }
  const r = await fetch(path, init);
  const data = await r.json();
  return data;
}

function setStatus(state, text) {
  S.status = state;
  document.body.dataset.state = state;
  $('#status').textContent = text;
}

// ---------------------------------------------------------------- the form (from the spec)
const NUMBER_KINDS = new Set(['int', 'float']);

function fieldInput(f) {
  const id = 'f-' + f.key.replaceAll('.', '-');
  if (f.kind === 'enum') {
    const s = el('select', { id, name: f.key });
    for (const c of f.choices) s.append(el('option', { value: c, text: c }));
    return s;
  }
  if (f.kind === 'bool') return el('input', { id, name: f.key, type: 'checkbox' });
  if (f.kind === 'str_list') return el('textarea', { id, name: f.key, placeholder: 'one per line' });
  if (f.kind === 'pairs') {
    const box = el('div', { id, class: 'pairs' });
    for (const c of f.columns) {
      box.append(el('label', { class: 'small', text: c }),
        el('input', { type: 'text', name: `${f.key}.${c}`, dataset: { col: c },
          placeholder: 'numbers, comma separated' }));
    }
    return box;
  }
  if (f.kind === 'measured') {
    const box = el('div', { id, class: 'measured' });
    box.append(el('span', { class: 'summary small', text: 'no data' }),
      el('input', { type: 'file', accept: '.csv,text/csv', name: f.key + '.upload' }));
    return box;
  }
  const placeholder = f.required ? 'required' : (f.default === null ? 'derived' : String(f.default));
  return el('input', { id, name: f.key, type: 'text', placeholder,
    inputmode: NUMBER_KINDS.has(f.kind) ? 'decimal' : null, spellcheck: 'false' });
}

function buildForm() {
  const form = $('#form');
  for (const g of S.spec.groups) {
    const fs = el('fieldset', { dataset: { table: g.table } },
      el('legend', { text: g.table ? `[${g.table}]` : 'design' }));
    for (const f of g.fields) {
      const title = [f.doc, f.reason && `(${f.reason})`].filter(Boolean).join(' ');
      const row = el('div', { class: 'field', dataset: { key: f.key, kind: f.kind } },
        el('label', { class: 'name', for: 'f-' + f.key.replaceAll('.', '-'), text: f.name, title }),
        el('div', { class: 'row' }, fieldInput(f), el('span', { class: 'unit', text: f.unit }),
          el('span', { class: 'range', text: f.kind === 'enum' ? '' : f.range })),
        el('div', { class: 'help', text: f.doc }),
        el('div', { class: 'error', role: 'alert' }));
      fs.append(row);
    }
    form.append(fs);
  }
  form.addEventListener('input', onEdit);
  form.addEventListener('change', onEdit);
}

function fieldOf(key) { return S.spec.fields[key]; }

function fmtNumber(v) { return typeof v === 'number' ? String(v) : (v ?? ''); }

function fillForm() {
  for (const row of document.querySelectorAll('#form .field')) {
    const key = row.dataset.key, f = fieldOf(key), v = S.values[key];
    if (f.kind === 'enum') $('select', row).value = v ?? f.default;
    else if (f.kind === 'bool') $('input', row).checked = v ?? f.default ?? false;
    else if (f.kind === 'str_list') $('textarea', row).value = Array.isArray(v) ? v.join('\n') : (v ?? '');
    else if (f.kind === 'pairs') {
      for (const inp of row.querySelectorAll('input[data-col]')) {
        const col = v ? v[inp.dataset.col] : '';
        inp.value = Array.isArray(col) ? col.join(', ') : (col ?? '');
      }
    } else if (f.kind === 'measured') {
      $('.summary', row).textContent = measuredSummary(v);
    } else $('input', row).value = fmtNumber(v);
  }
}

function measuredSummary(v) {
  if (!v || !v.position_mm) return 'no data: upload a CSV (position_mm,phi_deg,w_mm)';
  return `${v.position_mm.length} stations × ${v.phi_deg.length} angles` + (v.source ? ` (${v.source})` : '');
}

function readField(row) {
  const key = row.dataset.key, f = fieldOf(key);
  if (f.kind === 'enum') return $('select', row).value;
  if (f.kind === 'bool') return $('input', row).checked;
  if (f.kind === 'str_list') return $('textarea', row).value;
  if (f.kind === 'pairs') {
    const out = {};
    for (const inp of row.querySelectorAll('input[data-col]')) out[inp.dataset.col] = inp.value;
    return out;
  }
  if (f.kind === 'measured') return S.values[key];
  return $('input', row).value;
}

let timer = null;
function onEdit(ev) {
  const row = ev.target.closest('.field');
  if (!row) return;
  if (ev.target.type === 'file') {
    if (ev.type === 'change') upload(row, ev.target);
    return;
  }
  const value = readField(row);
  // a text field fires 'change' on blur after its 'input' events: nothing new then
  if (JSON.stringify(value) === JSON.stringify(S.values[row.dataset.key])) return;
  S.values[row.dataset.key] = value;
  S.editTime = performance.now();
  // until the new design is back, the downloads would be of the previous one
  setStatus('editing', 'editing…');
  $('#dl-design').setAttribute('aria-disabled', 'true');
  const f = fieldOf(row.dataset.key);
  clearTimeout(timer);
  const wait = (f.selector || ev.type === 'change') ? 0 : 80;
  timer = setTimeout(() => redesign(S.editTime), wait);
}

function showApplicable() {
  const shown = new Set(S.applicable);
  for (const row of document.querySelectorAll('#form .field')) row.hidden = !shown.has(row.dataset.key);
  for (const fs of document.querySelectorAll('fieldset')) {
    fs.hidden = !fs.querySelector('.field:not([hidden])');
  }
}

function clearErrors() {
  for (const row of document.querySelectorAll('#form .field.has-error')) {
    row.classList.remove('has-error');
    $('.error', row).textContent = '';
  }
  $('#form-error').hidden = true;
  $('#stale').hidden = true;
  document.body.dataset.stale = 'false';
}

function showError(err) {
  S.error = err;
  const row = err.field && document.querySelector(`#form .field[data-key="${CSS.escape(err.field)}"]`);
  if (row && !row.hidden) {
    row.classList.add('has-error');
    $('.error', row).textContent = err.message;
    row.scrollIntoView({ block: 'nearest' });
  } else {
    const b = $('#form-error');
    b.textContent = err.message;
    b.hidden = false;
  }
  if (S.result) { $('#stale').hidden = false; document.body.dataset.stale = 'true'; }
}

// ---------------------------------------------------------------- design round trip
async function redesign(t0 = performance.now()) {
  const seq = ++S.seq;
  setStatus('designing', 'designing…');
  let r;
  const tFetch = performance.now();
  try {
    // only the backlash curves on screen: the others come when the user switches (memo)
    r = await api('/api/design', { json: { values: S.values, curves: [curveKey()] } });
  } catch (e) {
    if (seq === S.seq) setStatus('failed', `request failed: ${e}`);
    return;
  }
  if (seq !== S.seq) return; // a newer edit is on its way
  S.applicable = r.applicable || S.applicable;
  showApplicable();
  clearErrors();
  if (!r.ok) {
    showError(r.error);
    setStatus('invalid', r.error.kind === 'design' ? 'design error — not computed' : 'invalid input — not computed');
    return;
  }
  S.error = null;
  S.result = r.result;
  S.token = r.token;
  S.designs += 1;
  syncUrl();
  $('#dl-design').setAttribute('aria-disabled', 'false');
  const tRender = performance.now();
  render(r.result);
  // latency from the edit to the table and plots on screen (after the next paint)
  await new Promise((ok) => requestAnimationFrame(() => ok()));
  S.lastLatencyMs = performance.now() - t0;
  S.latencies.push(S.lastLatencyMs);
  // where the time went: waiting before the request (debounce), the request (design_ms of it
  // on the server), drawing the table and plots
  S.timing = { wait_ms: tFetch - t0, request_ms: tRender - tFetch, design_ms: r.design_s * 1000,
    render_ms: performance.now() - tRender, memo: r.memo };
  document.body.dataset.designs = String(S.designs);
  setStatus('ok', `${r.result.name}: designed in ${(r.design_s * 1000).toFixed(0)} ms` +
    (r.memo ? ' (memo)' : '') + `, shown ${S.lastLatencyMs.toFixed(0)} ms after the edit`);
  // after the table and plots: the views the quick design leaves out, each its own request
  if (!r.complete) refreshChecks(seq); else S.checksFor = seq;
  refreshSnapshot(seq);
}

// the kinematics check (SW-KIN-001) needs the other model's envelope: asked for after the
// table and plots are on screen, so it does not delay them
async function refreshChecks(seq) {
  const r = await api('/api/checks', { json: { values: S.values } });
  if (seq !== S.seq || !r.ok) return;
  S.result.checks = r.checks;
  renderChecks(S.result);
  S.checksFor = seq;
}

// ---------------------------------------------------------------- views
const LABELS = {
  section: 'section', axial_position_mm: 'l (mm)', w0_mm: 'w0 (mm)',
  theta2_right_deg: 'θ2 right (°)', theta2_left_deg: 'θ2 left (°)', space_width_mm: 'space (mm)',
  x2: 'x2', tip_radius_mm: 'ra2 (mm)', root_radius_mm: 'rf2 (mm)',
  fit_max_deviation_right_um: 'fit dev. R (μm)', fit_max_deviation_left_um: 'fit dev. L (μm)',
  min_backlash_spatial_right_um: 'j min R (μm)', min_backlash_spatial_left_um: 'j min L (μm)',
  min_backlash_planar_right_um: 'j min planar R (μm)', min_backlash_planar_left_um: 'j min planar L (μm)',
  mesh_start_spatial_right_deg: 'mesh from (°)', mesh_end_spatial_right_deg: 'mesh to (°)',
  engaged_pairs_min: 'pairs min', engaged_pairs_max: 'pairs max',
};

function render(res) {
  const z = res.summary;
  $('#summary').textContent = `${res.name}: z1 = ${z.z1}, z2 = ${z.z2}, ${z.sections} sections; ` +
    `meshing zone (right flank) spatial ${z.meshing_zone_spatial_deg.toFixed(2)}°, planar ` +
    `${z.meshing_zone_planar_deg.toFixed(2)}°; engaged pairs spatial ` +
    `${z.engaged_pairs_spatial[0]}–${z.engaged_pairs_spatial[1]}, planar ` +
    `${z.engaged_pairs_planar[0]}–${z.engaged_pairs_planar[1]}`;
  renderTable(res);
  renderMap(res);
  renderCurves(res);
  renderChecks(res);
  const sel = $('#snap-section');
  if (sel.options.length !== z.sections) {
    sel.replaceChildren(...Array.from({ length: z.sections }, (_, i) =>
      el('option', { value: String(i + 1), text: String(i + 1) })));
    sel.value = String(Math.ceil(z.sections / 2));
  }
}

function renderTable(res) {
  const all = $('#all-columns').checked;
  const cols = all ? res.columns : res.shown_columns;
  const idx = cols.map((c) => res.columns.indexOf(c));
  const thead = $('#sections thead'), tbody = $('#sections tbody');
  thead.replaceChildren(el('tr', {}, ...cols.map((c) => el('th', { title: c, text: LABELS[c] || c }))));
  tbody.replaceChildren(...res.rows.map((row) => el('tr', { dataset: { section: row[0] } },
    ...idx.map((i, j) => el('td', { dataset: { col: cols[j] }, text: row[i] })))));
}

// j from -10 to 30 um: interference red, contact (|j| <= ~1 um) white, then blue
const MAP_COLORS = [[0, '#8c1020'], [0.22, '#f4a582'], [0.25, '#ffffff'], [0.28, '#eff3ff'],
  [0.5, '#9ecae1'], [1, '#08306b']];

function curveKey() { return `${$('#map-design').value}_${$('#map-side').value}`; }

function renderMap(res) {
  const b = res.backlash, key = curveKey();
  const z = b.sections.map((s) => s.curves[key]);
  const y = b.sections.map((s) => s.index);
  const [lo, hi] = b.mesh_range_deg;
  const trace = {
    type: 'heatmap', x: b.phi_deg, y, z, zmin: -10, zmax: 30, colorscale: MAP_COLORS,
    colorbar: { title: { text: 'j (μm)' } }, hoverongaps: false,
    customdata: b.sections.map((s) => b.phi_deg.map(() => s.axial_position_mm)),
    hovertemplate: 'φ = %{x:.2f}°<br>section %{y} (l = %{customdata:.2f} mm)<br>j = %{z:.3f} μm<extra></extra>',
  };
  const layout = {
    margin: { l: 60, r: 20, t: 10, b: 45 },
    xaxis: { title: { text: 'φ, material angle of the FS tooth (°)' }, range: [lo - 4, hi + 4] },
    yaxis: { title: { text: 'section' }, dtick: 1, autorange: 'reversed' },
    uirevision: 'map',
  };
  Plotly.react('map', [trace], layout, { displaylogo: false, responsive: true });
}

function renderCurves(res) {
  const b = res.backlash, key = curveKey();
  const traces = b.sections.map((s) => ({
    type: 'scatter', mode: 'lines', name: `S${s.index}`, x: b.phi_deg, y: s.curves[key],
    meta: s.axial_position_mm,
    hovertemplate: 'φ = %{x:.2f}°<br>section ' + s.index + ' (l = %{meta:.2f} mm)<br>j = %{y:.3f} μm<extra></extra>',
  }));
  const [lo, hi] = b.mesh_range_deg;
  const layout = {
    margin: { l: 60, r: 20, t: 10, b: 45 },
    xaxis: { title: { text: 'φ (°)' }, range: [lo - 4, hi + 4], zeroline: false },
    yaxis: { title: { text: 'j (μm)' }, range: [-10, 60], zeroline: true },
    shapes: [{ type: 'line', xref: 'paper', x0: 0, x1: 1, y0: b.threshold_um, y1: b.threshold_um,
      line: { dash: 'dot', color: '#999', width: 1 } }],
    hovermode: 'closest', uirevision: 'curves', legend: { orientation: 'h', y: 1.1 },
  };
  Plotly.react('curves', traces, layout, { displaylogo: false, responsive: true });
}

function renderChecks(res) {
  $('#checks').replaceChildren(...res.checks.map((c) => el('li', { class: c.status, dataset: { code: c.code } },
    el('span', { class: 'badge', text: c.status }), el('code', { text: c.code }),
    el('strong', { text: c.title + ': ' }), document.createTextNode(c.message))));
}

// ---------------------------------------------------------------- measured CSV upload
async function upload(row, input) {
  const file = input.files[0];
  if (!file) return;
  const err = $('.error', row);
  if (file.size > 256 * 1024) {
    row.classList.add('has-error');
    err.textContent = `${file.name}: larger than 256 KiB`;
    return;
  }
  const waves = S.values['gear.wave_count'] || '2';
  const r = await fetch(`/api/measured?waves=${encodeURIComponent(waves)}&name=${encodeURIComponent(file.name)}`,
    { method: 'POST', headers: { 'Content-Type': 'text/csv' }, body: await file.text() });
  const data = await r.json();
  input.value = '';
  if (!data.ok) {
    row.classList.add('has-error');
    err.textContent = data.error.message;
    return;
  }
  S.values['wave_generator.measured_data'] = data.value;
  S.values['wave_generator.shape'] = 'measured';
  fillForm();
  $('.summary', row).textContent = measuredSummary(data.value) + ` (${data.name})`;
  redesign();
}

// ---------------------------------------------------------------- jobs (bundle, solids)
async function startJob(kind, extra, box, onDone, onFail) {
  const r = await api('/api/jobs', { json: { kind, values: S.values, ...extra } });
  box.hidden = false;
  const label = $('.label', box), bar = $('progress', box), link = $('.file', box);
  link.hidden = true;
  if (!r.ok) {
    label.textContent = r.error.message;
    if (onFail) onFail(r.error);
    return;
  }
  let job = r.job;
  S.job = job;
  $('.cancel', box).onclick = () => api(`/api/jobs/${job.id}/cancel`, { method: 'POST', json: {} });
  $('.cancel', box).hidden = false;
  for (;;) {
    bar.max = job.total; bar.value = job.done;
    label.textContent = `${job.label} (${job.done}/${job.total}, ${job.elapsed_s.toFixed(1)} s)`;
    if (['done', 'error', 'cancelled'].includes(job.state)) break;
    await new Promise((ok) => setTimeout(ok, kind === 'cad' ? 100 : 250));
    job = (await api(`/api/jobs/${job.id}`)).job;
    S.job = job;
  }
  $('.cancel', box).hidden = true;
  if (job.state === 'error') label.textContent = `failed: ${job.message}`;
  if (job.state === 'cancelled') label.textContent = 'cancelled';
  if (job.state === 'done') {
    label.textContent = `done in ${job.elapsed_s.toFixed(1)} s`;
    if (job.file) {
      link.href = `/api/jobs/${job.id}/file`;
      link.setAttribute('download', job.file);
      link.hidden = false;
    }
    if (onDone) await onDone(job);
  }
}

$('#dl-bundle').addEventListener('click', () => startJob('bundle', {}, $('#bundle-job'), (job) => {
  $('.file', $('#bundle-job')).click();
}));

// ---------------------------------------------------------------- 3D view (three.js)
const view = (() => {
  const canvas = $('#view3d');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color('#eef1f5');
  const camera = new THREE.PerspectiveCamera(35, canvas.width / canvas.height, 0.1, 10000);
  camera.position.set(0, -150, 120);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(1, -1, 2);
  scene.add(sun);
  const controls = new THREE.OrbitControls(camera, canvas);
  const draw = () => renderer.render(scene, camera);
  controls.addEventListener('change', draw);
  let meshes = [];
  function resize() {
    const w = canvas.clientWidth || canvas.width, h = canvas.clientHeight || canvas.height;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    draw();
  }
  window.addEventListener('resize', resize);
  function show(parts) {
    for (const m of meshes) { scene.remove(m); m.geometry.dispose(); m.material.dispose(); }
    meshes = [];
    const box = new THREE.Box3();
    let triangles = 0;
    for (const p of parts) {
      const nv = new DataView(p.buffer).getUint32(0, true), nt = new DataView(p.buffer).getUint32(4, true);
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(p.buffer, 8, nv * 3), 3));
      g.setIndex(new THREE.BufferAttribute(new Uint32Array(p.buffer, 8 + nv * 12, nt * 3), 1));
      g.computeVertexNormals();
      g.computeBoundingBox();
      box.union(g.boundingBox);
      const color = new THREE.Color(...p.colour);
      const m = new THREE.Mesh(g, new THREE.MeshStandardMaterial({ color, metalness: 0.15, roughness: 0.55, side: THREE.DoubleSide }));
      scene.add(m);
      meshes.push(m);
      triangles += nt;
    }
    const centre = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3()).length();
    controls.target.copy(centre);
    camera.position.copy(centre).add(new THREE.Vector3(0.15, -0.9, 0.6).normalize().multiplyScalar(size * 1.6));
    camera.near = size / 100; camera.far = size * 20;
    camera.updateProjectionMatrix();
    controls.update();
    resize();
    S.scene = { meshes: meshes.length, triangles, size };
    canvas.dataset.triangles = String(triangles);
  }
  resize();
  return { show };
})();

async function show3d(teeth) {
  const parts = $('#cad-all').checked ? ['circular_spline', 'flexspline', 'wave_generator'] : ['circular_spline'];
  const t0 = performance.now();
  await startJob('cad', { teeth, parts }, $('#cad-job'), async (job) => {
    const bufs = [];
    for (const [name, info] of Object.entries(job.parts)) {
      const r = await fetch(`/api/jobs/${job.id}/mesh/${name}`);
      bufs.push({ name, buffer: await r.arrayBuffer(), colour: info.colour });
    }
    view.show(bufs);
    S.last3dMs = performance.now() - t0;
    $('.label', $('#cad-job')).textContent += ` — ${S.scene.triangles} triangles, ${(S.last3dMs / 1000).toFixed(1)} s`;
  });
}
$('#cad-few').addEventListener('click', () => show3d(parseInt($('#cad-teeth').value, 10) || 5));
$('#cad-ring').addEventListener('click', () => show3d(null));

// ---------------------------------------------------------------- meshing snapshot
async function refreshSnapshot(seq = S.seq) {
  const section = parseInt($('#snap-section').value, 10) || 1;
  const phase = parseInt($('#snap-phase').value, 10) || 0;
  const r = await api('/api/snapshot', { json: { values: S.values, section, phase } });
  if (seq !== S.seq || !r.ok) return;
  renderSnapshot(r.snapshot);
}

function renderSnapshot(v) {
  S.snapshot = { section: v.section, phase: v.phase, teeth: v.fs.length, wg_angle_deg: v.wg_angle_deg };
  $('#snap-phase-text').textContent = `${v.phase}/${v.phases} of a pitch (WG angle ${v.wg_angle_deg.toFixed(3)}°)`;
  const cs = { type: 'scatter', mode: 'lines', x: v.cs[0], y: v.cs[1], fill: 'toself', name: 'CS (fitted)',
    fillcolor: '#c7cdd6', line: { color: '#3f3f3f', width: 1 }, hoverinfo: 'skip' };
  const fs = v.fs.map((t, i) => ({ type: 'scatter', mode: 'lines', x: t[0], y: t[1], fill: 'toself',
    fillcolor: 'rgba(70,130,200,0.75)', line: { color: '#1f4e89', width: 1 }, showlegend: i === 0,
    name: 'FS teeth', legendgroup: 'fs', text: `FS tooth at φ = ${v.fs_material_angles_deg[i].toFixed(3)}°`,
    hoverinfo: 'text' }));
  const axis = { type: 'scatter', mode: 'lines', x: v.major_axis[0], y: v.major_axis[1], name: 'WG major axis',
    line: { color: 'black', dash: 'dash', width: 1 }, hoverinfo: 'skip' };
  const layout = {
    margin: { l: 60, r: 20, t: 28, b: 45 },
    title: { text: `section ${v.section} (l = ${v.axial_position_mm.toFixed(2)} mm), true scale`, font: { size: 12 } },
    xaxis: { title: { text: 'x′ tangential (mm)' }, range: v.x_range },
    yaxis: { title: { text: 'y′ radial (mm)' }, range: v.y_range, scaleanchor: 'x', scaleratio: 1 },
    uirevision: 'snapshot', legend: { orientation: 'h', y: 1.12 },
  };
  Plotly.react('snapshot', [cs, ...fs, axis], layout, { displaylogo: false, responsive: true });
}
$('#snap-section').addEventListener('change', () => refreshSnapshot());
$('#snap-phase').addEventListener('input', () => refreshSnapshot());

// ---------------------------------------------------------------- load rating (a job)
async function buildLoadForm() {
  const spec = await api('/api/load-spec');
  const box = $('#load-form'), more = el('details', {}, el('summary', { text: 'more load inputs (materials, FS, WG, FE)' }));
  const inner = el('div', { class: 'fields' });
  more.append(inner);
  for (const g of spec.groups) {
    for (const f of g.fields) {
      const id = 'l-' + f.key.replaceAll('.', '-');
      let input;
      if (f.kind === 'enum') {
        input = el('select', { id, name: f.key });
        for (const c of f.choices) input.append(el('option', { value: c, text: c }));
        input.value = f.default;
      } else {
        const placeholder = f.required ? 'required' : (f.default === null ? 'derived' : String(f.default));
        input = el('input', { id, name: f.key, type: 'text', placeholder, spellcheck: 'false' });
      }
      const row = el('div', { class: 'field', dataset: { key: f.key } },
        el('label', { class: 'name', for: id, text: f.key.replace(/^load\./, ''), title: f.doc }),
        el('div', { class: 'row' }, input, el('span', { class: 'unit', text: f.unit }),
          el('span', { class: 'range', text: f.kind === 'enum' ? '' : f.range })),
        el('div', { class: 'help', text: f.doc }), el('div', { class: 'error', role: 'alert' }));
      (['load.torque_Nm', 'load.rated_torque_Nm'].includes(f.key) ? box : inner).append(row);
    }
  }
  box.append(more);
  $('#l-load-torque_Nm').value = '100';
  // a load input the user gives (or the link / design file gave) goes into the URL and into the
  // downloaded design file's [load] table; the prefilled torque does not until it is edited
  for (const type of ['input', 'change']) {
    box.addEventListener(type, (ev) => {
      const row = ev.target.closest('.field');
      if (!row) return;
      S.loadGiven.add(row.dataset.key);
      syncUrl();
    });
  }
}

// the load form's given values as URL parameters (load.KEY=TEXT)
function loadQuery() {
  const p = new URLSearchParams();
  for (const row of document.querySelectorAll('#load-form .field')) {
    const v = $('input, select', row).value;
    if (S.loadGiven.has(row.dataset.key) && v !== '') p.append(row.dataset.key, v);
  }
  return p.toString();
}

// the page's state in its URL and in the design-file link: the design token and the load inputs
function syncUrl() {
  if (!S.token) return;
  const lq = loadQuery();
  const q = 's=' + S.token + (lq ? '&' + lq : '');
  history.replaceState(null, '', '?' + q);
  $('#dl-design').href = '/api/design-file?' + q;
}

function fillLoadForm(values) {
  for (const [key, text] of Object.entries(values || {})) {
    const inp = document.getElementById('l-' + key.replaceAll('.', '-'));
    if (!inp) continue;
    inp.value = text;
    S.loadGiven.add(key);
  }
}

function loadValues_() {
  const out = {};
  for (const row of document.querySelectorAll('#load-form .field')) {
    const inp = $('input, select', row);
    if (inp.value !== '') out[row.dataset.key] = inp.value;
  }
  return out;
}

function fillTable(id, header, rows) {
  $(`#${id} thead`).replaceChildren(el('tr', {}, ...header.map((h) => el('th', { text: h }))));
  $(`#${id} tbody`).replaceChildren(...rows.map((r) => el('tr', {}, ...r.map((c) => el('td', { text: c ?? '–' })))));
}

const n4 = (x) => (x === null || x === undefined ? '–' : String(Number(Number(x).toPrecision(4))));

function renderLoad(v) {
  S.load = v;
  $('#load-results').hidden = false;
  $('#load-of').textContent = `load rating of ${S.result ? S.result.name : 'the design'} (the design at the time of the run)`;
  fillTable('load-card', ['quantity', 'unit', 'spatial CS', 'planar CS'], v.card);
  fillTable('load-cases', ['design', 'T N·m', 'wind-up ′', 'loaded teeth', 'peak tooth force N',
    'peak line load N/mm', 'p0 MPa', 'root MPa', 'SF FS'], v.cases.map((c) => [c.design, n4(c.torque_Nm),
    n4(c.wind_up_arcmin), String(c.loaded_teeth), n4(c.max_tooth_force_N), n4(c.max_line_load_N_per_mm),
    n4(c.max_contact_pressure_MPa), n4(c.root_stress_MPa), n4(c.fatigue_safety_factor)]));
  const traces = ['spatial', 'planar'].map((k) => ({ type: 'scatter', mode: 'lines+markers', name: k,
    x: v.curves[k].wind_up_arcmin, y: v.curves[k].torque_Nm,
    hovertemplate: `${k}: T = %{y:.3g} N·m, wind-up %{x:.3f}′<extra></extra>` }));
  Plotly.react('load-curve', traces, { margin: { l: 60, r: 20, t: 10, b: 45 },
    xaxis: { title: { text: 'output wind-up (arcmin)' } }, yaxis: { title: { text: 'torque (N·m)' } },
    legend: { orientation: 'h', y: 1.1 } }, { displaylogo: false, responsive: true });
  $('#load-catalogue').hidden = !v.comparison;
  if (v.comparison) {
    fillTable('load-comparison', ['quantity', 'unit', 'computed spatial', 'computed planar', 'published',
      'spatial / published', 'source'], v.comparison.map((r) => [r.quantity, r.unit, n4(r.spatial),
      n4(r.planar), r.published === null ? 'not found' : n4(r.published),
      n4(r.ratio_spatial_to_published), `${r.label}: ${r.source}`]));
  }
}

$('#load-run').addEventListener('click', async () => {
  for (const row of document.querySelectorAll('#load-form .field.has-error')) {
    row.classList.remove('has-error');
    $('.error', row).textContent = '';
  }
  $('#load-error').hidden = true;
  await startJob('load', { load: loadValues_() }, $('#load-job'), (job) => renderLoad(job.load), (err) => {
    const row = err.parameter && document.querySelector(`#load-form .field[data-key="${CSS.escape(err.parameter)}"]`);
    if (row) { row.classList.add('has-error'); $('.error', row).textContent = err.message; } else {
      $('#load-error').textContent = err.message; $('#load-error').hidden = false;
    }
  });
});

// ---------------------------------------------------------------- start
$('#all-columns').addEventListener('change', () => S.result && renderTable(S.result));
for (const id of ['#map-side', '#map-design']) {
  $(id).addEventListener('change', () => {
    if (!S.result) return;
    if (S.result.backlash.sections[0].curves[curveKey()]) { renderMap(S.result); renderCurves(S.result); } else redesign();
  });
}

async function loadValues(query) {
  const init = await api('/api/init?' + query);
  if (!init.ok) {
    setStatus('invalid', init.error.message);
    return false;
  }
  S.values = init.values;
  fillForm();
  fillLoadForm(init.load);
  return true;
}

$('#preset').addEventListener('change', async (ev) => {
  if (!ev.target.value) return;
  if (await loadValues('example=' + encodeURIComponent(ev.target.value))) redesign();
});

async function start() {
  const spec = await api('/api/spec');
  spec.fields = {};
  for (const g of spec.groups) for (const f of g.fields) spec.fields[f.key] = f;
  S.spec = spec;
  buildForm();
  await buildLoadForm();
  const presets = await api('/api/presets');
  for (const p of presets.presets) $('#preset').append(el('option', { value: p, text: p }));
  const q = new URLSearchParams(location.search);
  const load = new URLSearchParams([...q].filter(([k]) => k.startsWith('load.'))).toString();
  const query = (q.get('s') ? 's=' + encodeURIComponent(q.get('s'))
    : (q.get('example') ? 'example=' + encodeURIComponent(q.get('example')) : '')) + (load ? '&' + load : '');
  if (await loadValues(query)) await redesign();
}
start();
