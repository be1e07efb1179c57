// The campaign page: stored campaigns, their runs (measured vs model 4/Rev), the identified matrix next
// to the model's, and the next cam. No libraries; everything here is served by cyclo-service itself.
'use strict';

// $, SVG_NS, ProblemError and call() come from common.js.
let current = null;   // the campaign shown
let cursor = null;    // next page of the list

function banner(text) {
  $('banner').textContent = text || '';
  $('banner').hidden = !text;
}

async function guarded(fn) {
  banner('');
  try {
    await fn();
  } catch (e) {
    const pointer = e.problem && e.problem.pointer;
    banner(pointer ? e.message + ' (' + pointer + ')' : e.message);
  }
}

function cell(tr, text, cls) {
  const td = document.createElement('td');
  td.textContent = text;
  if (cls) td.className = cls;
  tr.appendChild(td);
  return td;
}

// ---------- the list ----------

async function loadList(reset) {
  if (reset) { cursor = null; $('campaign_list').tBodies[0].textContent = ''; }
  const page = await call('GET', '/v1/campaigns?limit=20' + (cursor ? '&cursor=' + cursor : ''));
  for (const c of page.items) {
    const tr = document.createElement('tr');
    tr.dataset.id = c.id;
    const a = document.createElement('a');
    a.href = '#' + c.id;
    a.textContent = c.name;
    a.addEventListener('click', (ev) => { ev.preventDefault(); guarded(() => show(c.id)); });
    cell(tr, '').appendChild(a);
    cell(tr, c.id);
    cell(tr, String(c.run_count));
    $('campaign_list').tBodies[0].appendChild(tr);
  }
  cursor = page.next_cursor;
  $('more').hidden = !cursor;
}

async function create() {
  const harmonics = $('new_harmonics').value.split(',').map((s) => s.trim()).filter(Boolean).map(Number);
  const c = await call('POST', '/v1/campaigns', {
    name: $('new_name').value,
    case: {operating_point: {rpm: Number($('new_rpm').value), pitch: {amplitude_deg: Number($('new_amplitude').value)}}},
    harmonics,
  });
  await loadList(true);
  await show(c.id);
}

// ---------- one campaign ----------

function svgEl(name, attrs, parent) {
  const e = document.createElementNS(SVG_NS, name);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

// Amplitude of the 4/Rev hub force: sqrt of the sum of squares of the ct?_?_4 entries.
function fourPerRev(vib) {
  let s = 0;
  vib.labels.forEach((l, i) => { if (/_4$/.test(l)) s += vib.z[i] ** 2; });
  return Math.sqrt(s);
}

function drawBars(host, runs) {
  host.textContent = '';
  if (!runs.length) { host.textContent = 'no runs yet'; return; }
  const W = 560, H = 240, m = {l: 64, r: 12, t: 24, b: 40}, pw = W - m.l - m.r, ph = H - m.t - m.b;
  const svg = svgEl('svg', {viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': '4/Rev measured vs model', class: 'chart'}, host);
  svgEl('title', {}, svg).textContent = '4/Rev hub force harmonic, measured vs model, per run';
  const a = runs.map((r) => fourPerRev(r.measured)), b = runs.map((r) => fourPerRev(r.model));
  const hi = Math.max(1e-12, ...a, ...b) * 1.1;
  const sy = (v) => m.t + ph * (1 - v / hi);
  for (let k = 0; k <= 4; ++k) {
    const v = hi * k / 4;
    svgEl('line', {x1: m.l, x2: m.l + pw, y1: sy(v), y2: sy(v), class: 'grid'}, svg);
    svgEl('text', {x: m.l - 6, y: sy(v) + 4, 'text-anchor': 'end', class: 'tick'}, svg).textContent = v.toExponential(1);
  }
  const slot = pw / runs.length, bw = slot * 0.36;
  runs.forEach((r, i) => {
    const x = m.l + slot * i + slot * 0.14;
    svgEl('rect', {x, y: sy(a[i]), width: bw, height: m.t + ph - sy(a[i]), class: 'bar-base'}, svg)
      .appendChild(svgEl('title')).textContent = `${r.kind} measured ${a[i].toExponential(3)}`;
    svgEl('rect', {x: x + bw, y: sy(b[i]), width: bw, height: m.t + ph - sy(b[i]), class: 'bar-hhc'}, svg)
      .appendChild(svgEl('title')).textContent = `${r.kind} model ${b[i].toExponential(3)}`;
    svgEl('text', {x: x + bw, y: m.t + ph + 14, 'text-anchor': 'middle', class: 'tick'}, svg).textContent = `${i + 1} ${r.kind.slice(0, 4)}`;
  });
  svgEl('rect', {x: m.l + pw - 150, y: 6, width: 12, height: 10, class: 'bar-base'}, svg);
  svgEl('text', {x: m.l + pw - 132, y: 15, class: 'tick'}, svg).textContent = 'measured';
  svgEl('rect', {x: m.l + pw - 70, y: 6, width: 12, height: 10, class: 'bar-hhc'}, svg);
  svgEl('text', {x: m.l + pw - 52, y: 15, class: 'tick'}, svg).textContent = 'model';
  svgEl('text', {x: m.l + pw / 2, y: H - 6, 'text-anchor': 'middle', class: 'axis-label'}, svg).textContent = 'run';
}

async function show(id) {
  const c = await call('GET', '/v1/campaigns/' + id);
  current = c;
  $('detail').hidden = false;
  $('identification').hidden = true;
  $('next_cam').hidden = true;
  $('campaign_title').textContent = c.name;
  $('campaign_case').textContent = `${c.id} · harmonics ${c.harmonics.join(', ')} · case ${JSON.stringify(c.case)}`;
  const body = $('runs').tBodies[0];
  body.textContent = '';
  for (const r of c.runs) {
    const tr = document.createElement('tr');
    tr.dataset.id = r.id;
    cell(tr, r.kind + (r.reduced ? ' (record)' : ''));
    cell(tr, r.hhc.map((h) => `${h.harmonic}: ${h.sine_deg.toFixed(2)}, ${h.cosine_deg.toFixed(2)}`).join('; ') || '—');
    cell(tr, r.cam_id || '—');
    cell(tr, r.measured.j.toExponential(3));
    cell(tr, r.model.j.toExponential(3));
    body.appendChild(tr);
  }
  drawBars($('bars'), c.runs);
}

function showIdentification(doc) {
  const id = doc.identification;
  $('identification').hidden = false;
  $('fit').textContent = `${id.fit.runs} perturbation runs · residual rms ${id.fit.residual_rms.toExponential(2)} · ` +
    `condition number ${id.fit.condition_number.toFixed(2)}` +
    (id.model ? ` · relative difference to the model ${(100 * id.model.relative_difference).toFixed(1)} %` : '');
  const t = $('matrix');
  t.textContent = '';
  const head = document.createElement('tr');
  cell(head, '');
  for (const col of id.columns) cell(head, col + ' identified');
  if (id.model) for (const col of id.columns) cell(head, col + ' model');
  t.appendChild(head);
  id.rows.forEach((row, i) => {
    if (!/_4$/.test(row)) return;  // the 4/Rev rows carry the vibration
    const tr = document.createElement('tr');
    cell(tr, row);
    for (const v of id.matrix[i]) cell(tr, v.toExponential(3));
    if (id.model) for (const v of id.model.matrix[i]) cell(tr, v.toExponential(3), 'model');
    t.appendChild(tr);
  });
  const s = id.single_step;
  $('single_step').textContent = 'Single step: ' + s.inputs.map((h) => `n=${h.harmonic} ${h.amplitude_deg.toFixed(2)} deg at ${h.phase_deg.toFixed(1)} deg`).join(', ') +
    ` · predicted J reduction ${(100 * s.reduction.j).toFixed(1)} %`;
}

async function identify(order) {
  if (!current) return;
  const body = order ? {order_cam: true, cam: {bearing_od_mm: Number($('bearing_od_mm').value)}} : {};
  const doc = await call('POST', current.links.identification, body);
  showIdentification(doc);
  if (doc.cam) {
    $('next_cam').hidden = false;
    $('next_cam_id').textContent = 'Cam ' + doc.cam.id + ' stored.';
    $('next_stl').href = doc.cam.links.stl;
    $('next_svg').href = doc.cam.links.preview;
  }
}

// "3: 2, 0; 6: 0, 1" -> [{harmonic: 3, sine_deg: 2, cosine_deg: 0}, ...]
function parseHhc(text) {
  return text.split(';').map((s) => s.trim()).filter(Boolean).map((part) => {
    const m = part.match(/^(\d+)\s*:\s*(-?[\d.eE+-]+)\s*,\s*(-?[\d.eE+-]+)$/);
    if (!m) throw new Error(`HHC input "${part}" is not "harmonic: sine, cosine"`);
    return {harmonic: Number(m[1]), sine_deg: Number(m[2]), cosine_deg: Number(m[3])};
  });
}

async function addRun() {
  if (!current) return;
  const file = $('run_file').files[0];
  if (!file) throw new Error('choose a record file (CSV) first');
  const body = {
    kind: $('run_kind').value,
    hhc: parseHhc($('run_hhc').value),
    reduction: {record: {units: {time: $('unit_time').value, force: $('unit_force').value, torque: $('unit_torque').value},
                         csv: await file.text()}},
  };
  const cam = $('run_cam').value.trim();
  if (cam) body.cam_id = cam;
  await call('POST', current.links.runs, body);
  await show(current.id);
  await loadList(true);
}

function init() {
  $('add_run').addEventListener('click', () => guarded(addRun));
  $('more').addEventListener('click', () => guarded(() => loadList(false)));
  $('create').addEventListener('click', () => guarded(create));
  $('identify').addEventListener('click', () => guarded(() => identify(false)));
  $('order_next').addEventListener('click', () => guarded(() => identify(true)));
  $('token').addEventListener('change', () => guarded(() => loadList(true)));
  guarded(async () => {
    await loadList(true);
    const hash = location.hash.slice(1);
    if (/^[0-9A-Z]{26}$/.test(hash)) await show(hash);
  });
}

init();
