// The campaign page: stored campaigns, their runs (measured vs model, per z component and as the 4/Rev
// magnitude), one run's reduced record, the perturbation cams, the identified matrix next to the model's,
// the single step's predicted z, and the next cam; the confirmation cams around the optimum and their runs'
// J against amplitude next to the model's; the rig's stored calibrations (Bode plot and table, new
// ones from CSV tables). Runs are added from a record (with optional tare records before and after) and
// deleted when posted by mistake. No libraries; everything here is served by cyclo-service.
'use strict';

// $, SVG_NS, ProblemError and call() come from common.js.
let current = null;     // the campaign shown
let cursor = null;      // next page of the list
let selectedRun = null; // id of the run whose details are shown
let runDetail = null;   // the GET .../runs/{id} document of the selected reduced run
let detailSeq = 0;      // discards run details that arrive after another run was chosen
let calibrations = [];  // the stored calibrations, newest first
let shownCalibration = null; // name of the calibration shown
let shownCal = null;    // its document

const CONDITION_WARN = 100;     // condition number of the perturbation inputs above which the fit is fragile
const RESIDUAL_WARN = 0.1;      // residual rms above this fraction of the baseline's rms z entry

function banner(text) {
  $('banner').textContent = text || '';
  $('banner').hidden = !text;
}

// Runs fn with the banner cleared and the given buttons disabled until it settles; a failure lands in the
// banner with its JSON pointer, and a pointer at /runs/i marks that run's row.
async function guarded(fn, ...buttons) {
  banner('');
  for (const tr of document.querySelectorAll('#runs tr.bad')) tr.classList.remove('bad');
  const held = buttons.filter((b) => b && !b.disabled);
  for (const b of held) { b.disabled = true; b.setAttribute('aria-busy', 'true'); }
  try {
    await fn();
  } catch (e) {
    const pointer = e.problem && e.problem.pointer;
    banner(pointer ? e.message + ' (' + pointer + ')' : e.message);
    const m = pointer && pointer.match(/^\/runs\/(\d+)/);
    if (m) $('runs').tBodies[0].rows[Number(m[1])]?.classList.add('bad');
  } finally {
    for (const b of held) { b.disabled = false; b.removeAttribute('aria-busy'); }
  }
}

function cell(tr, text, cls) {
  const td = document.createElement('td');
  td.textContent = text;
  if (cls) td.className = cls;
  tr.appendChild(td);
  return td;
}

function headCell(tr, text, attrs) {
  const th = document.createElement('th');
  th.textContent = text;
  for (const [k, v] of Object.entries(attrs || {})) th.setAttribute(k, v);
  tr.appendChild(th);
  return th;
}

function link(href, text, opts) {
  const a = document.createElement('a');
  a.href = href;
  a.textContent = text;
  if (opts && opts.download) a.setAttribute('download', '');
  if (opts && opts.blank) a.target = '_blank';
  if (opts && opts.cls) a.className = opts.cls;
  return a;
}

// Number formatting: z entries and matrix figures in exponent form, physical values to 4 significant figures.
const isNum = (v) => typeof v === 'number' && Number.isFinite(v);
const expo = (v, d = 3) => (isNum(v) ? v.toExponential(d) : '—');
function sig(v, d = 4) {
  if (!isNum(v)) return '—';
  if (v === 0) return '0';
  const a = Math.abs(v);
  return a >= 1e-3 && a < 1e5 ? String(Number(v.toPrecision(d))) : v.toExponential(d - 1);
}
const fixed = (v, d = 2) => (isNum(v) ? v.toFixed(d) : '—');
const pm = (v, ci) => sig(v) + ' ± ' + sig(ci, 2);
const norm = (z) => Math.sqrt(z.reduce((s, x) => s + x * x, 0));

function hhcText(hhc) {
  return (hhc || []).map((h) => `${h.harmonic}: ${h.sine_deg.toFixed(2)}, ${h.cosine_deg.toFixed(2)}`).join('; ') || '—';
}

// The add-run form's syntax, exact numbers: "3: 2, 0; 6: 0, 1".
function hhcField(hhc) {
  return (hhc || []).map((h) => `${h.harmonic}: ${h.sine_deg}, ${h.cosine_deg}`).join('; ');
}

// "ctx_s_4" -> "C_Tx, sine part of the 4/Rev harmonic"
function describeLabel(label) {
  const m = /^ct([xy])_([sc])_(\d+)$/.exec(label);
  if (!m) return label;
  return `C_T${m[1]}, ${m[2] === 's' ? 'sine' : 'cosine'} part of the ${m[3]}/Rev harmonic (non-dimensional)`;
}

function runName(r, i) {
  return `${i + 1} ${r.kind}${r.reduced ? ' (record)' : ''}`;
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
  const body = {
    name: $('new_name').value,
    case: {operating_point: {rpm: Number($('new_rpm').value), pitch: {amplitude_deg: Number($('new_amplitude').value)}}},
    harmonics,
  };
  const calibration = $('new_calibration').value;
  if (calibration) body.calibration = calibration;
  const c = await call('POST', '/v1/campaigns', body);
  await loadList(true);
  await show(c.id);
}

// ---------- charts ----------

function svgEl(name, attrs, parent) {
  const e = document.createElementNS(SVG_NS, name);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

function legend(svg, x, y, items) {
  let at = x;
  for (const [cls, text] of items) {
    svgEl('rect', {x: at, y, width: 12, height: 10, class: cls}, svg);
    svgEl('text', {x: at + 16, y: y + 9, class: 'tick'}, svg).textContent = text;
    at += 24 + 7 * text.length;
  }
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
  legend(svg, m.l + pw - 150, 6, [['bar-base', 'measured'], ['bar-hhc', 'model']]);
  svgEl('text', {x: m.l + pw / 2, y: H - 6, 'text-anchor': 'middle', class: 'axis-label'}, svg).textContent = 'run';
  svgEl('text', {x: 12, y: m.t + ph / 2, 'text-anchor': 'middle', class: 'axis-label', transform: `rotate(-90 12 ${m.t + ph / 2})`}, svg)
    .textContent = '|C_T| at 4/Rev';
}

// Signed grouped bars: one group per label, one bar per series ({name, values, cls}).
function drawGrouped(host, labels, series, title) {
  host.textContent = '';
  if (!labels.length) return;
  const W = 720, H = 290, m = {l: 70, r: 12, t: 26, b: 64}, pw = W - m.l - m.r, ph = H - m.t - m.b;
  const svg = svgEl('svg', {viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': title, class: 'chart'}, host);
  svgEl('title', {}, svg).textContent = title;
  const all = series.flatMap((s) => s.values.filter(isNum));
  let lo = Math.min(0, ...all), hi = Math.max(0, ...all);
  if (hi - lo < 1e-300) { lo = -1e-12; hi = 1e-12; }
  const pad = 0.08 * (hi - lo);
  lo -= lo < 0 ? pad : 0;
  hi += hi > 0 ? pad : 0;
  const sy = (v) => m.t + ph * (hi - v) / (hi - lo);
  for (let k = 0; k <= 4; ++k) {
    const v = lo + (hi - lo) * k / 4;
    svgEl('line', {x1: m.l, x2: m.l + pw, y1: sy(v), y2: sy(v), class: 'grid'}, svg);
    svgEl('text', {x: m.l - 6, y: sy(v) + 4, 'text-anchor': 'end', class: 'tick'}, svg).textContent = v.toExponential(1);
  }
  svgEl('line', {x1: m.l, x2: m.l + pw, y1: sy(0), y2: sy(0), class: 'zero'}, svg);
  const slot = pw / labels.length, bw = slot * 0.8 / series.length;
  labels.forEach((label, i) => {
    const x0 = m.l + slot * i + slot * 0.1;
    series.forEach((s, k) => {
      const v = s.values[i];
      if (!isNum(v)) return;
      const y = Math.min(sy(v), sy(0)), h = Math.max(0.5, Math.abs(sy(v) - sy(0)));
      svgEl('rect', {x: x0 + k * bw, y, width: bw, height: h, class: s.cls}, svg)
        .appendChild(svgEl('title')).textContent = `${label} ${s.name} ${v.toExponential(3)}`;
    });
    const tx = m.l + slot * (i + 0.5), ty = m.t + ph + 8;
    svgEl('text', {x: tx, y: ty, 'text-anchor': 'end', class: 'tick', transform: `rotate(-55 ${tx} ${ty})`}, svg).textContent = label;
  });
  legend(svg, m.l + 4, 6, series.map((s) => [s.cls, s.name]));
  svgEl('text', {x: 12, y: m.t + ph / 2, 'text-anchor': 'middle', class: 'axis-label', transform: `rotate(-90 12 ${m.t + ph / 2})`}, svg)
    .textContent = 'z entry (non-dimensional)';
}

// Phase-averaged channels, one panel each, sharing the azimuth axis: mean line and ±scatter band.
function drawPhaseAverage(host, panels) {
  host.textContent = '';
  const W = 720, panelH = 150, gap = 26, m = {l: 70, r: 12, t: 10, b: 36};
  const H = m.t + panels.length * panelH + (panels.length - 1) * gap + m.b, pw = W - m.l - m.r;
  const svg = svgEl('svg', {viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': 'phase-averaged hub forces against azimuth', class: 'chart'}, host);
  svgEl('title', {}, svg).textContent = 'Phase-averaged hub forces against azimuth, mean ± 1 standard deviation over revolutions';
  const sx = (deg) => m.l + pw * deg / 360;
  panels.forEach((p, k) => {
    const top = m.t + k * (panelH + gap), ph = panelH - 8;
    const az = p.pa.azimuth_deg, mean = p.pa.mean, sc = p.pa.scatter || mean.map(() => 0);
    let lo = Math.min(...mean.map((v, i) => v - sc[i])), hi = Math.max(...mean.map((v, i) => v + sc[i]));
    if (!(hi - lo > 1e-9 * Math.max(1, Math.abs(hi)))) { const c = (hi + lo) / 2, d = Math.max(1e-3, Math.abs(c) * 0.05); lo = c - d; hi = c + d; }
    const pad = 0.06 * (hi - lo);
    lo -= pad; hi += pad;
    const sy = (v) => top + ph * (hi - v) / (hi - lo);
    for (let j = 0; j <= 3; ++j) {
      const v = lo + (hi - lo) * j / 3;
      svgEl('line', {x1: m.l, x2: m.l + pw, y1: sy(v), y2: sy(v), class: 'grid'}, svg);
      svgEl('text', {x: m.l - 6, y: sy(v) + 4, 'text-anchor': 'end', class: 'tick'}, svg).textContent = sig(v, 3);
    }
    for (let deg = 0; deg <= 360; deg += 90) svgEl('line', {x1: sx(deg), x2: sx(deg), y1: top, y2: top + ph, class: 'grid'}, svg);
    const upper = az.map((a, i) => `${sx(a).toFixed(1)},${sy(mean[i] + sc[i]).toFixed(1)}`);
    const lower = az.map((a, i) => `${sx(a).toFixed(1)},${sy(mean[i] - sc[i]).toFixed(1)}`).reverse();
    svgEl('polygon', {points: upper.concat(lower).join(' '), class: 'band ' + p.cls}, svg)
      .appendChild(svgEl('title')).textContent = `${p.name} mean ± 1 standard deviation`;
    svgEl('polyline', {points: az.map((a, i) => `${sx(a).toFixed(1)},${sy(mean[i]).toFixed(1)}`).join(' '), class: 'trace ' + p.cls}, svg);
    svgEl('text', {x: 12, y: top + ph / 2, 'text-anchor': 'middle', class: 'axis-label', transform: `rotate(-90 12 ${top + ph / 2})`}, svg)
      .textContent = `${p.name} (${p.unit})`;
  });
  const bottom = H - m.b;
  for (let deg = 0; deg <= 360; deg += 90) svgEl('text', {x: sx(deg), y: bottom + 14, 'text-anchor': 'middle', class: 'tick'}, svg).textContent = String(deg);
  svgEl('text', {x: m.l + pw / 2, y: H - 6, 'text-anchor': 'middle', class: 'axis-label'}, svg).textContent = 'azimuth (deg)';
}

// ---------- one campaign ----------

function campaignCaseText(c) {
  const op = (c.case && c.case.operating_point) || {};
  const parts = [];
  if (isNum(op.rpm)) parts.push(`${op.rpm} RPM`);
  if (op.pitch && isNum(op.pitch.amplitude_deg)) parts.push(`pitch amplitude ${op.pitch.amplitude_deg} deg`);
  return parts.join(' · ');
}

async function show(id) {
  const c = await call('GET', '/v1/campaigns/' + id);
  const sameCampaign = current && current.id === c.id;
  current = c;
  $('detail').hidden = false;
  $('identification').hidden = true;
  $('next_cam').hidden = true;
  singleStep = null;
  $('campaign_title').textContent = c.name;
  $('campaign_case').textContent = `${c.id} · harmonics ${c.harmonics.join(', ')} · ${campaignCaseText(c) || 'case'} · case ${JSON.stringify(c.case)}`;
  showCampaignCalibration(c);
  if (!sameCampaign) {
    selectedRun = null;
    runDetail = null;
    $('run_detail').hidden = true;
    $('perturbation_items').hidden = true;
    $('perturbation_items').tBodies[0].textContent = '';
    $('confirmation_items').hidden = true;
    $('confirmation_items').tBodies[0].textContent = '';
    $('conf_source').textContent = '';
    $('run_calibration').value = '';  // a run's own calibration does not carry over to another campaign
  }
  fillHarmonicSelect($('pert_harmonic'), c.harmonics);
  fillHarmonicSelect($('conf_harmonic'), c.harmonics);

  const body = $('runs').tBodies[0];
  body.textContent = '';
  for (const r of c.runs) {
    const tr = document.createElement('tr');
    tr.dataset.id = r.id;
    tr.tabIndex = 0;
    tr.title = 'show this run';
    cell(tr, r.kind + (r.reduced ? ' (record)' : ''));
    cell(tr, hhcText(r.hhc));
    cell(tr, r.cam_id || '—');
    cell(tr, r.measured.j.toExponential(3));
    cell(tr, r.model.j.toExponential(3));
    const open = () => guarded(() => selectRun(r.id));
    tr.addEventListener('click', open);
    tr.addEventListener('keydown', (ev) => { if (ev.key === 'Enter' || ev.key === ' ') { ev.preventDefault(); open(); } });
    body.appendChild(tr);
  }
  if (selectedRun && !c.runs.some((r) => r.id === selectedRun)) { selectedRun = null; $('run_detail').hidden = true; }
  markSelected();
  fillZRunSelect();
  drawComponents();
  drawBars($('bars'), c.runs);
  refreshConfirmation();  // not awaited: the model curve follows on its own
  if (selectedRun) await selectRun(selectedRun);
}

function showCampaignCalibration(c) {
  const p = $('campaign_calibration');
  p.textContent = '';
  p.dataset.calibration = c.calibration || '';
  if (c.calibration) {
    const a = link('#', c.calibration, {cls: 'mono'});
    a.title = 'show this calibration';
    a.addEventListener('click', (ev) => { ev.preventDefault(); guarded(() => showCalibration(c.calibration)); });
    p.append('Calibration ', a, ': corrects the harmonics of every run\'s record unless the run names its own.');
  } else {
    p.append('No calibration: records are reduced as measured unless a run names a calibration.');
  }
  fillCalibrationSelects();
  if (shownCal) drawBode($('cal_plot'), shownCal);  // the campaign's harmonic frequencies on it
}

function markSelected() {
  for (const tr of $('runs').tBodies[0].rows) tr.classList.toggle('selected', tr.dataset.id === selectedRun);
}

// ---------- z per component ----------

function fillZRunSelect() {
  const sel = $('z_run');
  const kept = selectedRun || sel.value;
  sel.textContent = '';
  current.runs.forEach((r, i) => {
    const o = document.createElement('option');
    o.value = r.id;
    o.textContent = runName(r, i);
    sel.appendChild(o);
  });
  if (current.runs.some((r) => r.id === kept)) sel.value = kept;
  else if (current.runs.length) sel.value = current.runs[current.runs.length - 1].id;
}

function drawComponents() {
  const runs = current.runs;
  const t = $('components');
  t.tHead.textContent = '';
  t.tBodies[0].textContent = '';
  drawZPlot();
  if (!runs.length) return;
  const labels = runs[0].model.labels;
  const h1 = t.tHead.insertRow(), h2 = t.tHead.insertRow();
  headCell(h1, 'component', {rowspan: 2});
  runs.forEach((r, i) => {
    const th = headCell(h1, runName(r, i), {colspan: 2, title: r.id});
    th.className = 'group';
    headCell(h2, 'measured');
    headCell(h2, 'model').className = 'model';
  });
  labels.forEach((label, k) => {
    const tr = t.tBodies[0].insertRow();
    tr.dataset.label = label;
    const td = cell(tr, label, 'label');
    td.title = describeLabel(label);
    if (/_4$/.test(label)) tr.className = 'four';
    for (const r of runs) {
      const a = r.measured.z[k], b = r.model.z[k];
      cell(tr, expo(a), 'group-start');
      const mc = cell(tr, expo(b), 'model');
      if (isNum(a) && isNum(b)) mc.title = `measured − model ${expo(a - b, 2)}`;
    }
  });
}

function drawZPlot() {
  const host = $('z_plot');
  const r = current.runs.find((x) => x.id === $('z_run').value);
  if (!r) { host.textContent = 'no runs yet'; return; }
  const i = current.runs.indexOf(r);
  drawGrouped(host, r.model.labels, [
    {name: 'measured', values: r.measured.z, cls: 'bar-base'},
    {name: 'model', values: r.model.z, cls: 'bar-hhc'},
  ], `z per component, run ${runName(r, i)}: measured vs model`);
}

// ---------- one run ----------

function summaryRow(t, name, value, cls) {
  const tr = t.insertRow();
  headCell(tr, name);
  const td = cell(tr, value);
  if (cls) tr.className = cls;
  return td;
}

async function selectRun(id) {
  const r = current && current.runs.find((x) => x.id === id);
  if (!r) return;
  const seq = ++detailSeq;
  selectedRun = id;
  markSelected();
  if ($('z_run').value !== id) { $('z_run').value = id; drawZPlot(); }
  const i = current.runs.indexOf(r);
  $('run_detail').hidden = false;
  $('run_title').textContent = `Run ${runName(r, i)}`;
  const t = $('run_summary');
  t.textContent = '';
  summaryRow(t, 'id', r.id).className = 'mono';
  summaryRow(t, 'added', r.created_at);
  summaryRow(t, 'HHC inputs', (r.hhc || []).map((h) =>
    `${h.harmonic}/Rev: sine ${h.sine_deg.toFixed(2)}, cosine ${h.cosine_deg.toFixed(2)} deg (amplitude ${h.amplitude_deg.toFixed(2)} deg at ${h.phase_deg.toFixed(1)} deg)`).join('; ') || 'none');
  summaryRow(t, 'measured', `J ${expo(r.measured.j)} · V ${expo(r.measured.v)} · source ${r.measured.source}`);
  summaryRow(t, 'model', `J ${expo(r.model.j)} · V ${expo(r.model.v)}`);
  const dz = r.measured.z.map((v, k) => v - r.model.z[k]), nm = norm(r.model.z);
  summaryRow(t, '|z measured − z model|', `${expo(norm(dz))}` + (nm > 0 ? ` (${(100 * norm(dz) / nm).toFixed(1)} % of |z model|)` : ''));

  $('run_cam_links').hidden = !r.cam_id;
  if (r.cam_id) {
    $('run_cam_id').textContent = r.cam_id;
    $('run_cam_preview').href = `/v1/cams/${r.cam_id}/preview.svg`;
    $('run_cam_stl').href = `/v1/cams/${r.cam_id}/cam.stl`;
  }
  $('run_no_record').hidden = r.reduced;
  $('run_reduction').hidden = true;
  runDetail = null;
  if (!r.reduced) return;
  $('run_loading').hidden = false;
  let doc;
  try {
    doc = await call('GET', `${current.links.runs}/${id}`);
  } finally {
    if (seq === detailSeq) $('run_loading').hidden = true;
  }
  if (seq !== detailSeq) return;  // another run was chosen meanwhile
  runDetail = doc;
  showReduction(doc);
}

function showReduction(doc) {
  const red = doc.reduction;
  if (!red) { $('run_no_record').hidden = false; return; }
  $('run_reduction').hidden = false;
  const t = $('reduction_summary');
  t.textContent = '';
  summaryRow(t, 'revolutions', String(red.revolutions));
  const sp = red.speed || {};
  summaryRow(t, 'speed', `${fixed(sp.rpm_mean, 2)} ± ${fixed(sp.rpm_std, 2)} RPM (mean ± std; min ${fixed(sp.rpm_min, 2)}, max ${fixed(sp.rpm_max, 2)})`);
  if (red.air) summaryRow(t, 'air density', `${sig(red.air.density_kg_m3)} kg/m³ (${red.air.source})`);
  const ta = red.tare;
  if (ta) {
    // The offsets subtracted are the tare means interpolated in time to the middle of the record.
    const tare = summaryRow(t, 'tare', ta.applied
      ? `applied: Fx ${sig(ta.fx_n)} N, Fy ${sig(ta.fy_n)} N, Mz ${sig(ta.mz_n_m)} N m subtracted (at mid-record; interpolated in time between the tare records)`
      : 'none applied (no tare records): the forces as measured');
    tare.parentElement.dataset.row = 'tare';
    tare.parentElement.classList.add(ta.applied ? 'tare-applied' : 'tare-none');
    const drift = summaryRow(t, 'tare drift (after − before)', ta.applied
      ? `Fx ${sig(ta.drift_fx_n)} N, Fy ${sig(ta.drift_fy_n)} N, Mz ${sig(ta.drift_mz_n_m)} N m` +
        (ta.drift_fx_n === 0 && ta.drift_fy_n === 0 && ta.drift_mz_n_m === 0 ? ' (none: a single tare record, or two alike)' : '')
      : '— (no tare records)');
    drift.parentElement.dataset.row = 'tare-drift';
  }
  const mn = red.mean;
  if (mn) {
    summaryRow(t, 'mean', `Fx ${sig(mn.fx_n)} N, Fy ${sig(mn.fy_n)} N, Mz ${sig(mn.mz_n_m)} N m`);
    summaryRow(t, 'thrust', `${sig(mn.thrust_n)} N at ${fixed(mn.thrust_direction_deg, 1)} deg · C_T ${sig(mn.ct)}`);
    summaryRow(t, 'power', `${sig(mn.power_w)} W · C_P ${sig(mn.cp)} · power loading ${sig(mn.power_loading_n_per_w)} N/W`);
  }
  const cal = red.calibration;
  summaryRow(t, 'calibration', cal
    ? `${cal.name === null ? 'given inline' : cal.name} · corrects ${(cal.axes || []).join(', ') || 'no axis'}`
    : 'none: the harmonics as measured');
  if (red.vibration) summaryRow(t, 'vibration', `J ${expo(red.vibration.j)} · V ${expo(red.vibration.v)} · from the ${red.vibration.source} harmonics`);

  const ch = red.channels || {};
  const panels = [];
  for (const [key, name, cls] of [['fx', 'Fx', 'fx'], ['fy', 'Fy', 'fy']]) {
    const c = ch[key];
    if (c && c.phase_average && c.phase_average.azimuth_deg && c.phase_average.azimuth_deg.length)
      panels.push({name, unit: c.unit || 'N', pa: c.phase_average, cls});
  }
  if (panels.length) drawPhaseAverage($('phase_plot'), panels);
  else $('phase_plot').textContent = 'no phase average in this reduction';
  drawHarmonics();
}

// The harmonic orders that enter z (the labels' n), shown in bold.
function vibrationOrders() {
  const out = new Set();
  if (current && current.runs.length)
    for (const l of current.runs[0].model.labels) { const m = /_(\d+)$/.exec(l); if (m) out.add(Number(m[1])); }
  return out;
}

function drawHarmonics() {
  if (!runDetail || !runDetail.reduction) return;
  const red = runDetail.reduction, key = $('harm_channel').value;
  const c = (red.channels || {})[key];
  const fRev = red.speed && isNum(red.speed.rpm_mean) ? red.speed.rpm_mean / 60 : NaN;
  const orders = vibrationOrders();
  const t = $('harmonics');
  t.textContent = '';
  const unit = (c && c.unit) || '';
  const head = t.createTHead().insertRow();
  for (const h of ['n', 'frequency (Hz)', `sine (${unit})`, `cosine (${unit})`, `amplitude (${unit})`, 'phase (deg)']) headCell(head, h);
  const body = t.createTBody();
  for (const h of (c && c.harmonics) || []) {
    const tr = body.insertRow();
    if (orders.has(h.n)) tr.className = 'vib';
    cell(tr, String(h.n));
    cell(tr, isNum(fRev) ? fixed(h.n * fRev, 1) : '—');
    cell(tr, pm(h.sine, h.sine_ci95));
    cell(tr, pm(h.cosine, h.cosine_ci95));
    cell(tr, pm(h.amplitude, h.amplitude_ci95));
    cell(tr, fixed(h.phase_deg, 1));
  }
  const corr = red.corrected && red.corrected[key];
  $('corrected_box').hidden = !(red.corrected && Object.keys(red.corrected).length);
  const ct = $('corrected');
  ct.textContent = '';
  if (!corr) {
    if (!$('corrected_box').hidden) ct.createTBody().insertRow().insertCell().textContent =
      `no transfer function for ${key} (corrected: ${Object.keys(red.corrected).join(', ')})`;
    return;
  }
  const chead = ct.createTHead().insertRow();
  for (const h of ['n', 'frequency (Hz)', `amplitude (${unit})`, 'phase (deg)', '|H|', '∠H (deg)', 'flag']) headCell(chead, h);
  const cbody = ct.createTBody();
  for (const h of corr) {
    const tr = cbody.insertRow();
    const cls = [];
    if (orders.has(h.n)) cls.push('vib');
    if (h.near_resonance) cls.push('resonance');
    tr.className = cls.join(' ');
    cell(tr, String(h.n));
    cell(tr, fixed(h.frequency_hz, 1));
    cell(tr, pm(h.amplitude, h.amplitude_ci95));
    cell(tr, fixed(h.phase_deg, 1));
    cell(tr, sig(h.h_magnitude));
    cell(tr, fixed(h.h_phase_deg, 1));
    cell(tr, h.near_resonance ? '⚠ near resonance' : '');
  }
}

// ---------- perturbation cams ----------

function parseAmplitudes(text, what = 'perturbation') {
  const parts = text.split(',').map((s) => s.trim()).filter(Boolean);
  if (!parts.length) throw new Error(`give at least one ${what} amplitude in degrees, e.g. "2, 4"`);
  return parts.map((s) => {
    const v = Number(s);
    if (!Number.isFinite(v)) throw new Error(`${what} amplitude "${s}" is not a number (degrees, comma-separated)`);
    return v;
  });
}

// The options of a harmonic select: the campaign's harmonics, the choice kept when it is one of them.
function fillHarmonicSelect(sel, harmonics) {
  const kept = sel.value;
  sel.textContent = '';
  for (const n of harmonics) {
    const o = document.createElement('option');
    o.value = String(n);
    o.textContent = `${n}/Rev`;
    sel.appendChild(o);
  }
  if (harmonics.map(String).includes(kept)) sel.value = kept;
}

// The last cells of a row of ordered cams (perturbation and confirmation items): the cam id, its files
// and a button that fills the add-run form with the cam and its inputs as a run of `kind`.
function camCells(tr, item, kind) {
  tr.dataset.cam = item.cam.id;
  cell(tr, item.cam.id, 'mono');
  const files = cell(tr, '', 'downloads');
  files.append(link(item.cam.links.stl, 'STL', {download: true, cls: 'stl'}), ' ',
               link(item.cam.links.preview, 'preview', {blank: true, cls: 'preview'}), ' ',
               link(item.cam.links.dxf, 'DXF', {download: true, cls: 'dxf'}));
  const use = document.createElement('button');
  use.type = 'button';
  use.className = 'small use';
  use.textContent = 'Use for the next run';
  use.title = 'fill the add-run form with this cam and its inputs';
  use.addEventListener('click', () => prefillRun(item, kind));
  cell(tr, '').appendChild(use);
}

async function orderPerturbation() {
  if (!current) return;
  const body = {
    harmonic: Number($('pert_harmonic').value),
    amplitudes_deg: parseAmplitudes($('pert_amplitudes').value),
    cam: {bearing_od_mm: Number($('pert_od').value)},
  };
  const doc = await call('POST', current.links.perturbation_cams, body);
  const tb = $('perturbation_items').tBodies[0];
  tb.textContent = '';
  for (const item of doc.items) {
    const tr = tb.insertRow();
    cell(tr, item.component);
    cell(tr, String(item.amplitude_deg));
    cell(tr, hhcText(item.hhc));
    camCells(tr, item, 'perturbation');
  }
  $('perturbation_items').hidden = false;
}

function prefillRun(item, kind) {
  $('run_kind').value = kind;
  $('run_hhc').value = hhcField(item.hhc);
  $('run_cam').value = item.cam.id;
  $('add_run_box').open = true;
  $('add_run_box').scrollIntoView({block: 'nearest'});
  $('run_file').focus();
}

// ---------- confirmation cams (thesis 8.4.4) ----------

// Cams at amplitudes on either side of the optimum at its phase; their runs' measured J against amplitude,
// next to the model's J(A) at that phase.
const CONFIRM_FACTORS = [0.5, 0.75, 1, 1.25, 1.5];  // of the single step's amplitude, for the prefill
const CONFIRM_PHASE_TOL = 0.5;  // deg: a run's input phase this close to the chosen one lies on the line
const CONFIRM_CURVE_POINTS = 13;
const CONFIRM_CURVE_SPAN = 1.6; // the model curve runs to this multiple of the largest amplitude plotted
const HHC_MAX_DEG = 30;         // the largest HHC input amplitude the service takes
const AMP_EPS = 1e-9;           // an input smaller than this (deg) is no input

let singleStep = null;    // {campaign, inputs} of the identification on screen
let confSeq = 0;          // discards model curves computed for an earlier choice
let confTimer = null;
const modelJCache = new Map();

// The distance of two phases of harmonic n (deg), modulo the period 360/n of theta = A sin(n (psi + phase)).
function phaseGap(a, b, n) {
  const p = 360 / n, d = (((a - b) % p) + p) % p;
  return Math.min(d, p - d);
}

function confirmationPhase() {
  const text = $('conf_phase').value.trim();
  return text === '' ? NaN : Number(text);
}

// After an identification: the single step's input at the chosen harmonic (or its largest input), its
// phase, and amplitudes at 0.5 ... 1.5 times its amplitude.
function prefillConfirmation(inputs) {
  const sel = $('conf_harmonic');
  const usable = inputs.filter((h) => current.harmonics.includes(h.harmonic) && h.amplitude_deg > AMP_EPS);
  const h = usable.find((x) => String(x.harmonic) === sel.value) ||
            usable.reduce((best, x) => (!best || x.amplitude_deg > best.amplitude_deg ? x : best), null);
  if (!h) { $('conf_source').textContent = 'The single step has no input at the campaign\'s harmonics: nothing to confirm.'; return; }
  sel.value = String(h.harmonic);
  $('conf_phase').value = String(h.phase_deg);
  const all = [...new Set(CONFIRM_FACTORS.map((f) => Number((f * h.amplitude_deg).toFixed(2))))];
  const amps = all.filter((a) => a > 0 && a <= HHC_MAX_DEG);
  $('conf_amplitudes').value = amps.join(', ');
  $('conf_source').textContent = `Prefilled from the single step: ${h.harmonic}/Rev, ${fixed(h.amplitude_deg)} deg at phase ${fixed(h.phase_deg)} deg; ` +
    `amplitudes ${CONFIRM_FACTORS.join(', ')} × ${fixed(h.amplitude_deg)} deg` +
    (amps.length < all.length ? ` (those above ${HHC_MAX_DEG} deg left out)` : '') + '.';
}

async function orderConfirmation() {
  if (!current) return;
  const phase = confirmationPhase();
  if (!Number.isFinite(phase)) throw new Error('give the constant phase in degrees (an identification fills in the single step\'s)');
  const body = {
    harmonic: Number($('conf_harmonic').value),
    phase_deg: phase,
    amplitudes_deg: parseAmplitudes($('conf_amplitudes').value, 'confirmation'),
    cam: {bearing_od_mm: Number($('conf_od').value)},
  };
  const campaignId = current.id;
  const doc = await call('POST', current.links.confirmation_cams, body);
  if (!current || current.id !== campaignId) return;  // another campaign is shown now
  const tb = $('confirmation_items').tBodies[0];
  tb.textContent = '';
  for (const item of doc.items) {
    const tr = tb.insertRow();
    tr.dataset.amplitude = String(item.amplitude_deg);
    cell(tr, String(item.amplitude_deg));
    cell(tr, hhcText(item.hhc));
    camCells(tr, item, 'other');
  }
  $('confirmation_items').hidden = false;
}

// What the plot shows for the chosen harmonic and phase: the baseline at amplitude 0 and every run whose
// inputs are one input at that harmonic with its phase within CONFIRM_PHASE_TOL.
function confirmationData() {
  const n = Number($('conf_harmonic').value), phase = confirmationPhase();
  const points = [];
  if (current && n > 0) {
    current.runs.forEach((r, i) => {
      const inputs = (r.hhc || []).filter((h) => h.amplitude_deg > AMP_EPS);
      let a = null;
      if (r.kind === 'baseline') a = 0;
      else if (Number.isFinite(phase) && inputs.length === 1 && inputs[0].harmonic === n &&
               phaseGap(inputs[0].phase_deg, phase, n) <= CONFIRM_PHASE_TOL) a = inputs[0].amplitude_deg;
      if (a !== null && isNum(r.measured.j)) points.push({run: r, index: i, amplitude: a, j: r.measured.j});
    });
  }
  const shown = singleStep && current && singleStep.campaign === current.id && !$('identification').hidden;
  const step = shown ? singleStep.inputs.find((h) => h.harmonic === n && h.amplitude_deg > AMP_EPS) || null : null;
  let aMax = Math.max(0, ...points.map((p) => p.amplitude), step ? step.amplitude_deg : 0);
  if (!(aMax > 0)) {  // nothing off zero yet: the amplitudes about to be ordered set the range
    const typed = $('conf_amplitudes').value.split(',').map(Number).filter((v) => v > 0 && v <= HHC_MAX_DEG);
    aMax = Math.max(0, ...typed);
  }
  return {n, phase, points, step, aMax};
}

async function modelJ(caseDoc, n, amplitude, phase) {
  const key = JSON.stringify([caseDoc, n, amplitude, phase]);
  if (modelJCache.has(key)) return modelJCache.get(key);
  const hhc = amplitude > 0 ? [{harmonic: n, amplitude_deg: amplitude, phase_deg: phase}] : [];
  const doc = await call('POST', '/v1/performance', {...caseDoc, hhc});
  if (modelJCache.size > 2000) modelJCache.clear();
  modelJCache.set(key, doc.vibration.j);
  return doc.vibration.j;
}

// Redraws the plot: the points at once, then the model curve as it is computed (a newer redraw wins).
async function drawConfirmation() {
  const seq = ++confSeq;
  if (!current) return;
  const d = confirmationData();
  const canCurve = Number.isFinite(d.phase) && d.aMax > 0;
  drawConfirmationPlot($('conf_plot'), d, null);
  $('conf_note').textContent = !Number.isFinite(d.phase) ? 'Give the phase (an identification fills in the single step\'s) for the runs on the line and the model curve.'
    : canCurve ? 'Computing the model curve…' : 'No amplitude to plot yet: give the amplitudes or add runs.';
  if (!canCurve) return;
  const caseDoc = current.case || {};
  const top = Math.min(HHC_MAX_DEG, CONFIRM_CURVE_SPAN * d.aMax);
  const curve = [];
  for (let k = 0; k < CONFIRM_CURVE_POINTS; ++k) {
    const a = Number((top * k / (CONFIRM_CURVE_POINTS - 1)).toFixed(6));
    let j;
    try {
      j = await modelJ(caseDoc, d.n, a, d.phase);
    } catch (e) {
      if (seq !== confSeq) return;
      $('conf_note').textContent = 'The model curve could not be computed.';
      throw e;
    }
    if (seq !== confSeq) return;
    curve.push([a, j]);
  }
  drawConfirmationPlot($('conf_plot'), d, curve);
  $('conf_note').textContent = `${d.points.length} run${d.points.length === 1 ? '' : 's'} at ${d.n}/Rev, phase ${fixed(d.phase)} ± ${CONFIRM_PHASE_TOL} deg` +
    ' (the baseline at amplitude 0); the curve is the model\'s J at that phase.';
}

// Called after anything the plot depends on changed; problems go to the banner.
function refreshConfirmation() {
  clearTimeout(confTimer);
  confTimer = null;
  return guarded(drawConfirmation);
}

// For typing in the phase and amplitude fields: one redraw once the typing pauses.
function refreshConfirmationSoon() {
  clearTimeout(confTimer);
  confTimer = setTimeout(refreshConfirmation, 300);
}

const KIND_CLASS = {baseline: 'baseline', optimum: 'optimum', perturbation: 'perturbation', other: 'other'};

function drawConfirmationPlot(host, d, curve) {
  host.textContent = '';
  const W = 720, H = 300, m = {l: 78, r: 16, t: 28, b: 44}, pw = W - m.l - m.r, ph = H - m.t - m.b;
  const title = `Measured J against HHC amplitude at ${d.n}/Rev, phase ${isNum(d.phase) ? fixed(d.phase) : '—'} deg, and the model's J(A)`;
  const svg = svgEl('svg', {viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': title, class: 'chart confirmation'}, host);
  svgEl('title', {}, svg).textContent = title;
  const curveTop = curve && curve.length ? curve[curve.length - 1][0] : 0;
  let x1 = Math.max(d.aMax, curveTop, ...d.points.map((p) => p.amplitude));
  if (!(x1 > 0)) x1 = 1;
  const js = d.points.map((p) => p.j).concat(curve ? curve.map((c) => c[1]) : []).filter(isNum);
  let y1 = Math.max(0, ...js) * 1.1;
  if (!(y1 > 0)) y1 = 1e-12;
  const sx = (a) => m.l + pw * a / x1, sy = (j) => m.t + ph * (1 - j / y1);
  for (const v of niceTicks(0, y1, 5)) {
    if (v > y1) continue;
    svgEl('line', {x1: m.l, x2: m.l + pw, y1: sy(v), y2: sy(v), class: v === 0 ? 'zero' : 'grid'}, svg);
    svgEl('text', {x: m.l - 6, y: sy(v) + 4, 'text-anchor': 'end', class: 'tick'}, svg).textContent = v === 0 ? '0' : v.toExponential(1);
  }
  for (const v of niceTicks(0, x1, 8)) {
    if (v > x1) continue;
    svgEl('line', {x1: sx(v), x2: sx(v), y1: m.t, y2: m.t + ph, class: 'grid'}, svg);
    svgEl('text', {x: sx(v), y: m.t + ph + 14, 'text-anchor': 'middle', class: 'tick'}, svg).textContent = sig(v, 3);
  }
  if (d.step) {
    const x = sx(d.step.amplitude_deg);
    const off = isNum(d.phase) ? phaseGap(d.step.phase_deg, d.phase, d.n) : NaN;
    svgEl('line', {x1: x, x2: x, y1: m.t, y2: m.t + ph, class: 'conf-step', 'data-amplitude': d.step.amplitude_deg}, svg)
      .appendChild(svgEl('title')).textContent = `single step: ${fixed(d.step.amplitude_deg)} deg at phase ${fixed(d.step.phase_deg)} deg` +
        (off > CONFIRM_PHASE_TOL ? ` (${fixed(off, 1)} deg off the phase plotted)` : '');
    svgEl('text', {x: x + 4, y: m.t + 10, class: 'tick'}, svg).textContent = `single step ${fixed(d.step.amplitude_deg)} deg`;
  }
  if (curve && curve.length) {
    svgEl('polyline', {points: curve.map(([a, j]) => `${sx(a).toFixed(1)},${sy(j).toFixed(1)}`).join(' '),
                       class: 'conf-model', 'data-count': curve.length}, svg)
      .appendChild(svgEl('title')).textContent = `model J(A) at phase ${fixed(d.phase)} deg`;
  }
  for (const p of d.points) {
    svgEl('circle', {cx: sx(p.amplitude).toFixed(1), cy: sy(p.j).toFixed(1), r: 4.5,
                     class: `conf-point ${KIND_CLASS[p.run.kind] || 'other'}`,
                     'data-run': p.run.id, 'data-amplitude': p.amplitude, 'data-j': p.j}, svg)
      .appendChild(svgEl('title')).textContent =
        `run ${runName(p.run, p.index)}: amplitude ${fixed(p.amplitude)} deg, measured J ${expo(p.j)}, model J ${expo(p.run.model.j)}`;
  }
  if (!d.points.length) svgEl('text', {x: m.l + pw / 2, y: m.t + ph / 2, 'text-anchor': 'middle', class: 'tick'}, svg).textContent = 'no runs on this line yet';
  let at = m.l + 4;
  for (const [cls, text] of [['baseline', 'baseline'], ['other', 'confirmation run'], ['optimum', 'optimum run']]) {
    svgEl('circle', {cx: at + 5, cy: 11, r: 4.5, class: `conf-point ${cls} key`}, svg);
    svgEl('text', {x: at + 14, y: 15, class: 'tick'}, svg).textContent = text;
    at += 24 + 6.5 * text.length;
  }
  svgEl('line', {x1: at, x2: at + 16, y1: 11, y2: 11, class: 'conf-model key'}, svg);
  svgEl('text', {x: at + 20, y: 15, class: 'tick'}, svg).textContent = 'model';
  svgEl('text', {x: m.l + pw / 2, y: H - 6, 'text-anchor': 'middle', class: 'axis-label'}, svg)
    .textContent = `HHC input amplitude A at ${d.n}/Rev (deg)`;
  svgEl('text', {x: 14, y: m.t + ph / 2, 'text-anchor': 'middle', class: 'axis-label', transform: `rotate(-90 14 ${m.t + ph / 2})`}, svg)
    .textContent = 'J = zᵀz (non-dimensional)';
}

// ---------- identification ----------

function showIdentification(doc) {
  const id = doc.identification;
  $('identification').hidden = false;
  const s = id.single_step;
  singleStep = {campaign: current.id, inputs: s.inputs};
  prefillConfirmation(s.inputs);
  refreshConfirmation();
  const baseRun = current.runs.find((r) => r.id === doc.baseline_run);
  const zBase = baseRun ? baseRun.measured.z : null;
  const baseRms = zBase && zBase.length ? norm(zBase) / Math.sqrt(zBase.length) : NaN;
  $('fit').textContent = `${id.fit.runs} perturbation runs · residual rms ${id.fit.residual_rms.toExponential(2)}` +
    (baseRms > 0 ? ` (${(100 * id.fit.residual_rms / baseRms).toFixed(1)} % of the baseline's rms z entry)` : '') +
    ` · condition number ${id.fit.condition_number.toFixed(2)} · rank ${s.rank} of ${id.columns.length} inputs` +
    (id.model ? ` · relative difference to the model ${(100 * id.model.relative_difference).toFixed(1)} %` : '');
  const warnings = [];
  if (!(id.fit.condition_number <= CONDITION_WARN))
    warnings.push(`condition number ${id.fit.condition_number.toFixed(1)} > ${CONDITION_WARN}: the perturbation inputs are nearly collinear; perturb the sine and cosine of each harmonic in separate runs`);
  if (baseRms > 0 && id.fit.residual_rms > RESIDUAL_WARN * baseRms)
    warnings.push(`residual rms is ${(100 * id.fit.residual_rms / baseRms).toFixed(0)} % of the baseline's rms z entry (> ${100 * RESIDUAL_WARN} %): the runs are not explained by one linear T; check the runs or repeat them`);
  if (s.rank < id.columns.length) warnings.push(`rank ${s.rank} < ${id.columns.length} inputs: the single step uses only part of the inputs`);
  $('ident_warning').textContent = warnings.length ? '⚠ ' + warnings.join('; ') : '';
  $('ident_warning').hidden = !warnings.length;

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
  $('single_step').textContent = 'Single step: ' + s.inputs.map((h) => `n=${h.harmonic} ${h.amplitude_deg.toFixed(2)} deg at ${h.phase_deg.toFixed(1)} deg`).join(', ') +
    ` · predicted J ${expo(s.predicted_j)} from ${expo(s.baseline_j)} · reduction of J ${(100 * s.reduction.j).toFixed(1)} %, of V ${(100 * s.reduction.v).toFixed(1)} %`;

  // z before and after the step.
  const atStep = id.model && id.model.at_single_step ? id.model.at_single_step.z : null;
  const series = [];
  if (zBase) series.push({name: 'baseline (measured)', values: zBase, cls: 'bar-base'});
  series.push({name: 'predicted', values: s.predicted_z, cls: 'bar-hhc'});
  if (atStep) series.push({name: 'model at the step', values: atStep, cls: 'bar-model'});
  drawGrouped($('predicted_plot'), id.rows, series, 'z per component: baseline and predicted after the single step');
  const pt = $('predicted');
  pt.tHead.textContent = '';
  pt.tBodies[0].textContent = '';
  pt.tFoot.textContent = '';
  const hr = pt.tHead.insertRow();
  headCell(hr, 'component');
  for (const sr of series) headCell(hr, sr.name);
  id.rows.forEach((row, k) => {
    const tr = pt.tBodies[0].insertRow();
    if (/_4$/.test(row)) tr.className = 'four';
    cell(tr, row, 'label').title = describeLabel(row);
    for (const sr of series) cell(tr, expo(sr.values[k]), sr.cls === 'bar-model' ? 'model' : '');
  });
  const fr = pt.tFoot.insertRow();
  headCell(fr, 'J = zᵀz');
  if (zBase) cell(fr, expo(s.baseline_j));
  cell(fr, expo(s.predicted_j));
  if (atStep) cell(fr, expo(id.model.at_single_step.j), 'model');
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

// ---------- calibrations ----------

const AXES = ['fx', 'fy', 'mz'];
const AXIS_NAME = {fx: 'Fx', fy: 'Fy', mz: 'Mz'};
const CAL_HEADER = ['frequency_hz', 'magnitude', 'phase_deg'];

function axesOf(cal) {
  return AXES.filter((a) => cal.axes && cal.axes[a]);
}

function calRangeText(cal) {
  const ax = axesOf(cal);
  const ranges = ax.map((a) => `${sig(cal.axes[a].min_hz)}–${sig(cal.axes[a].max_hz)}`);
  if (ranges.every((r) => r === ranges[0])) return ranges[0] || '—';
  return ax.map((a, i) => `${a} ${ranges[i]}`).join(', ');
}

function resonanceCount(cal) {
  return axesOf(cal).reduce((s, a) => s + (cal.axes[a].near_resonance_hz || []).length, 0);
}

// The flagged table frequencies as runs of neighbouring table points: "135–310 (36 points)".
function resonanceText(ax) {
  const flagged = new Set(ax.near_resonance_hz || []), runs = [];
  let open = null;
  for (const p of ax.points) {
    if (flagged.has(p.frequency_hz)) {
      if (open) { open.to = p.frequency_hz; ++open.n; } else runs.push(open = {from: p.frequency_hz, to: p.frequency_hz, n: 1});
    } else open = null;
  }
  return runs.map((r) => (r.n === 1 ? sig(r.from) : `${sig(r.from)}–${sig(r.to)} (${r.n} points)`)).join(', ');
}

const shortTime = (iso) => (typeof iso === 'string' ? iso.slice(0, 16).replace('T', ' ') : '—');

// Every stored calibration, newest first (a few pages at most: a rig is calibrated now and then).
async function loadCalibrations() {
  const all = [];
  let next = null;
  for (let page = 0; page < 20; ++page) {
    const doc = await call('GET', '/v1/calibrations?limit=100' + (next ? '&cursor=' + next : ''));
    all.push(...doc.items);
    next = doc.next_cursor;
    if (!next) break;
  }
  calibrations = all;
  const body = $('cal_list').tBodies[0];
  body.textContent = '';
  for (const cal of all) {
    const tr = body.insertRow();
    tr.dataset.name = cal.name;
    const a = link('#', cal.name);
    a.title = cal.description || 'show this calibration';
    a.addEventListener('click', (ev) => { ev.preventDefault(); guarded(() => showCalibration(cal.name)); });
    cell(tr, '').appendChild(a);
    cell(tr, axesOf(cal).join(', '));
    cell(tr, calRangeText(cal));
    const n = resonanceCount(cal);
    const td = cell(tr, String(n), n ? 'flagged' : '');
    td.title = 'near a resonance (Hz): ' + axesOf(cal).map((ax) => `${ax} ${resonanceText(cal.axes[ax]) || 'none'}`).join('; ');
    cell(tr, shortTime(cal.created_at)).title = cal.created_at;
    if (shownCalibration === cal.name) tr.classList.add('selected');
  }
  $('cal_empty').hidden = all.length > 0;
  fillCalibrationSelects();
}

function fillSelect(sel, first, names) {
  const kept = sel.value;
  sel.textContent = '';
  for (const [value, text] of [first, ...names.map((n) => [n, n])]) {
    const o = document.createElement('option');
    o.value = value;
    o.textContent = text;
    sel.appendChild(o);
  }
  sel.value = [first[0], ...names].includes(kept) ? kept : first[0];
}

function fillCalibrationSelects() {
  const names = calibrations.map((c) => c.name);
  fillSelect($('new_calibration'), ['', 'none'], names);
  const dflt = current && current.calibration;
  fillSelect($('run_calibration'), ['', `campaign default (${dflt || 'none'})`], names);
}

// A CSV table of one axis -> sorted points, each with the line it came from. Throws with the file and
// line number on the first malformed line.
function parseCalibrationCsv(text, what) {
  const lines = text.replace(/^\uFEFF/, '').split(/\r\n|\n|\r/);
  let header = null, cols = null;
  const points = [], seen = new Map();
  lines.forEach((raw, i) => {
    const line = raw.trim(), no = i + 1;
    if (!line || line.startsWith('#')) return;
    const fields = line.split(',').map((s) => s.trim());
    if (!header) {
      header = fields.map((s) => s.replace(/^"(.*)"$/, '$1').toLowerCase());
      cols = CAL_HEADER.map((name) => header.indexOf(name));
      const missing = CAL_HEADER.filter((_, k) => cols[k] < 0);
      if (missing.length)
        throw new Error(`${what}, line ${no}: the header line "${line}" lacks ${missing.join(', ')} (expected frequency_hz,magnitude,phase_deg)`);
      return;
    }
    if (fields.length !== header.length)
      throw new Error(`${what}, line ${no}: ${fields.length} fields where the header has ${header.length} ("${line}")`);
    const v = cols.map((c, k) => {
      const s = fields[c], x = s === '' ? NaN : Number(s);
      if (!Number.isFinite(x)) throw new Error(`${what}, line ${no}: ${CAL_HEADER[k]} "${s}" is not a number`);
      return x;
    });
    if (v[0] < 0) throw new Error(`${what}, line ${no}: frequency_hz ${String(v[0])} is negative`);
    if (!(v[1] > 0)) throw new Error(`${what}, line ${no}: magnitude ${String(v[1])} must be > 0 (|F_out| / |F_in|)`);
    if (seen.has(v[0])) throw new Error(`${what}, line ${no}: frequency ${String(v[0])} Hz again (first on line ${seen.get(v[0])})`);
    seen.set(v[0], no);
    points.push({line: no, point: {frequency_hz: v[0], magnitude: v[1], phase_deg: v[2]}});
  });
  if (!header) throw new Error(`${what}: empty file (expected a header line frequency_hz,magnitude,phase_deg and rows)`);
  if (points.length < 2) throw new Error(`${what}: ${points.length} data line${points.length === 1 ? '' : 's'}; a table needs at least two frequencies`);
  points.sort((a, b) => a.point.frequency_hz - b.point.frequency_hz);
  return points;
}

async function readCalibrationFile(axis) {
  const file = $('cal_file_' + axis).files[0];
  if (!file) return null;
  return parseCalibrationCsv(await file.text(), `${AXIS_NAME[axis]} table (${file.name})`);
}

// Shown next to a chosen file: its points and range, or what is wrong with it.
async function describeCalibrationFile(axis) {
  const info = $('cal_info_' + axis);
  info.classList.remove('bad');
  try {
    const pts = await readCalibrationFile(axis);
    info.textContent = pts ? `${pts.length} points, ${sig(pts[0].point.frequency_hz)}–${sig(pts[pts.length - 1].point.frequency_hz)} Hz` : '';
  } catch (e) {
    info.textContent = e.message;
    info.classList.add('bad');
  }
}

async function createCalibration() {
  $('cal_name').classList.remove('invalid');
  const body = {name: $('cal_name').value.trim()};
  const description = $('cal_description').value.trim();
  if (description) body.description = description;
  const lines = {};
  for (const axis of AXES) {
    const pts = await readCalibrationFile(axis);
    if (!pts) continue;
    body[axis] = {points: pts.map((p) => p.point)};
    lines[axis] = {file: $('cal_file_' + axis).files[0].name, lines: pts.map((p) => p.line)};
  }
  if (!AXES.some((a) => body[a])) throw new Error('choose a CSV table for at least one axis (Fx, Fy or Mz)');
  let cal;
  try {
    cal = await call('POST', '/v1/calibrations', body);
  } catch (e) {
    const pointer = e.problem && e.problem.pointer;
    if (pointer === '/name') $('cal_name').classList.add('invalid');
    // A pointer into a table names the CSV line it came from (the points are sent sorted, as read).
    const m = pointer && /^\/(fx|fy|mz)\/points\/(\d+)/.exec(pointer);
    if (m && lines[m[1]] && lines[m[1]].lines[Number(m[2])] !== undefined)
      e.message += ` [${lines[m[1]].file} line ${lines[m[1]].lines[Number(m[2])]}]`;
    throw e;
  }
  $('cal_name').value = '';
  $('cal_description').value = '';
  for (const axis of AXES) { $('cal_file_' + axis).value = ''; $('cal_info_' + axis).textContent = ''; }
  shownCalibration = cal.name;
  await loadCalibrations();
  renderCalibration(cal);
}

async function showCalibration(name) {
  const cal = await call('GET', '/v1/calibrations/' + encodeURIComponent(name));
  renderCalibration(cal);
  $('cal_detail').scrollIntoView({block: 'nearest'});
}

function renderCalibration(cal) {
  shownCal = cal;
  shownCalibration = cal.name;
  for (const tr of $('cal_list').tBodies[0].rows) tr.classList.toggle('selected', tr.dataset.name === cal.name);
  $('cal_detail').hidden = false;
  $('cal_title').textContent = 'Calibration ' + cal.name;
  $('cal_meta').textContent = `stored ${cal.created_at} · id ${cal.id} · axes ${axesOf(cal).join(', ')}`;
  $('cal_description_text').textContent = cal.description || '';
  $('cal_description_text').hidden = !cal.description;
  const t = $('cal_axes');
  t.textContent = '';
  const head = t.createTHead().insertRow();
  for (const h of ['axis', 'source', 'points', 'range (Hz)', 'near resonance (Hz)']) headCell(head, h);
  const body = t.createTBody();
  for (const a of axesOf(cal)) {
    const ax = cal.axes[a], tr = body.insertRow();
    const nr = ax.near_resonance_hz || [];
    if (nr.length) tr.className = 'resonance';
    cell(tr, AXIS_NAME[a]);
    cell(tr, ax.source);
    cell(tr, String(ax.points.length));
    cell(tr, `${sig(ax.min_hz)} – ${sig(ax.max_hz)}`);
    cell(tr, nr.length ? '⚠ ' + resonanceText(ax) : 'none');
  }
  const sel = $('cal_axis');
  const kept = sel.value;
  sel.textContent = '';
  for (const a of axesOf(cal)) {
    const o = document.createElement('option');
    o.value = a;
    o.textContent = AXIS_NAME[a];
    sel.appendChild(o);
  }
  if (axesOf(cal).includes(kept)) sel.value = kept;
  drawBode($('cal_plot'), cal);
  drawCalibrationTable();
}

function drawCalibrationTable() {
  const t = $('cal_table');
  t.textContent = '';
  const ax = shownCal && shownCal.axes[$('cal_axis').value];
  if (!ax) return;
  const flagged = new Set(ax.near_resonance_hz || []);
  const head = t.createTHead().insertRow();
  for (const h of ['frequency (Hz)', '|H|', '|H| (dB)', '∠H (deg)', 'flag']) headCell(head, h);
  const body = t.createTBody();
  for (const p of ax.points) {
    const tr = body.insertRow();
    const near = flagged.has(p.frequency_hz);
    if (near) tr.className = 'resonance';
    cell(tr, sig(p.frequency_hz, 6));
    cell(tr, sig(p.magnitude, 5));
    cell(tr, fixed(20 * Math.log10(p.magnitude), 2));
    cell(tr, fixed(p.phase_deg, 2));
    cell(tr, near ? '⚠ near resonance' : '');
  }
}

// Ticks at 1, 2 or 5 times a power of ten, about `count` of them across [lo, hi].
function niceTicks(lo, hi, count = 5) {
  const span = hi - lo;
  if (!(span > 0)) return [lo];
  const raw = span / count, p = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((k) => k * p).find((s) => s >= raw) || 10 * p;
  const out = [];
  for (let v = Math.ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

// Bode-style plot: 20 log10 |H| and the phase of H against frequency (linear; tables start at 0 Hz),
// one trace per axis, points near a resonance circled. With a campaign shown, its harmonic
// frequencies n f_rev that enter z are marked.
function drawBode(host, cal) {
  host.textContent = '';
  const axes = axesOf(cal);
  const W = 720, panelH = 170, gap = 30, m = {l: 64, r: 14, t: 40, b: 38};
  const H = m.t + 2 * panelH + gap + m.b, pw = W - m.l - m.r;
  const svg = svgEl('svg', {viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': `Bode plot of calibration ${cal.name}`, class: 'chart bode'}, host);
  svgEl('title', {}, svg).textContent = `Calibration ${cal.name}: |H| (dB) and phase (deg) against frequency (Hz), per axis`;
  const pts = axes.flatMap((a) => cal.axes[a].points);
  let f0 = Math.min(...pts.map((p) => p.frequency_hz)), f1 = Math.max(...pts.map((p) => p.frequency_hz));
  if (!(f1 > f0)) f1 = f0 + 1;
  const sx = (f) => m.l + pw * (f - f0) / (f1 - f0);
  const db = (p) => 20 * Math.log10(p.magnitude);
  const panels = [
    {key: 'mag', top: m.t, value: db, label: '|H| (dB)', fmt: (v) => sig(v, 3)},
    {key: 'phase', top: m.t + panelH + gap, value: (p) => p.phase_deg, label: 'phase (deg)', fmt: (v) => sig(v, 3)},
  ];
  const fTicks = niceTicks(f0, f1, 8);
  const marks = [];
  if (current && isNum(current.case?.operating_point?.rpm)) {
    const fRev = current.case.operating_point.rpm / 60;
    for (const n of [...vibrationOrders()].sort((a, b) => a - b)) if (n * fRev >= f0 && n * fRev <= f1) marks.push([n, n * fRev]);
  }
  for (const P of panels) {
    const ph = panelH - 6;
    const vals = pts.map(P.value);
    let lo = Math.min(...vals), hi = Math.max(...vals);
    if (!(hi - lo > 1e-9)) { lo -= 1; hi += 1; }
    const pad = 0.08 * (hi - lo);
    lo -= pad; hi += pad;
    const sy = (v) => P.top + ph * (hi - v) / (hi - lo);
    for (const v of niceTicks(lo, hi, 6)) {
      svgEl('line', {x1: m.l, x2: m.l + pw, y1: sy(v), y2: sy(v), class: v === 0 ? 'zero' : 'grid'}, svg);
      svgEl('text', {x: m.l - 6, y: sy(v) + 4, 'text-anchor': 'end', class: 'tick'}, svg).textContent = P.fmt(v);
    }
    for (const f of fTicks) svgEl('line', {x1: sx(f), x2: sx(f), y1: P.top, y2: P.top + ph, class: 'grid'}, svg);
    for (const [n, f] of marks) {
      svgEl('line', {x1: sx(f), x2: sx(f), y1: P.top, y2: P.top + ph, class: 'harmonic-mark'}, svg)
        .appendChild(svgEl('title')).textContent = `${n}/Rev of the campaign shown: ${sig(f)} Hz`;
      if (P.key === 'mag') svgEl('text', {x: sx(f), y: P.top - 3, 'text-anchor': 'middle', class: 'tick'}, svg).textContent = `${n}/Rev`;
    }
    for (const a of axes) {
      const ax = cal.axes[a], flagged = new Set(ax.near_resonance_hz || []);
      svgEl('polyline', {points: ax.points.map((p) => `${sx(p.frequency_hz).toFixed(1)},${sy(P.value(p)).toFixed(1)}`).join(' '),
                         class: `trace ${a}`, 'data-axis': a, 'data-panel': P.key}, svg);
      if (ax.points.length <= 80)
        for (const p of ax.points) svgEl('circle', {cx: sx(p.frequency_hz).toFixed(1), cy: sy(P.value(p)).toFixed(1), r: 2, class: `dot ${a}`}, svg);
      for (const p of ax.points) {
        if (!flagged.has(p.frequency_hz)) continue;
        svgEl('circle', {cx: sx(p.frequency_hz).toFixed(1), cy: sy(P.value(p)).toFixed(1), r: 5, class: 'resonance', 'data-axis': a}, svg)
          .appendChild(svgEl('title')).textContent =
            `${AXIS_NAME[a]} near a resonance at ${sig(p.frequency_hz)} Hz: |H| ${sig(p.magnitude)} (${fixed(db(p), 1)} dB), phase ${fixed(p.phase_deg, 1)} deg`;
      }
    }
    svgEl('text', {x: 12, y: P.top + ph / 2, 'text-anchor': 'middle', class: 'axis-label', transform: `rotate(-90 12 ${P.top + ph / 2})`}, svg)
      .textContent = P.label;
  }
  const bottom = H - m.b;
  for (const f of fTicks) svgEl('text', {x: sx(f), y: bottom + 14, 'text-anchor': 'middle', class: 'tick'}, svg).textContent = sig(f);
  svgEl('text', {x: m.l + pw / 2, y: H - 6, 'text-anchor': 'middle', class: 'axis-label'}, svg).textContent = 'frequency (Hz)';
  let at = m.l + 4;
  for (const a of axes) {
    svgEl('line', {x1: at, x2: at + 14, y1: 10, y2: 10, class: `trace ${a}`}, svg);
    svgEl('text', {x: at + 18, y: 14, class: 'tick'}, svg).textContent = AXIS_NAME[a];
    at += 48;
  }
  if (resonanceCount(cal)) {
    svgEl('circle', {cx: at + 6, cy: 10, r: 5, class: 'resonance key'}, svg);
    svgEl('text', {x: at + 16, y: 14, class: 'tick'}, svg).textContent = 'near a resonance';
  }
}

function closeCalibration() {
  shownCal = null;
  shownCalibration = null;
  $('cal_detail').hidden = true;
  for (const tr of $('cal_list').tBodies[0].rows) tr.classList.remove('selected');
}

// ---------- tare records ----------

const TARE_HEADER = ['time', 'fx', 'fy', 'mz'];
const TARE_NAME = {before: 'Tare before', after: 'Tare after'};

// A tare file's CSV text and a line about it; throws naming the file when its header lacks a column
// (the service checks the samples and points at /reduction/tare_before/... for the rest).
async function readTareFile(which) {
  const file = $(`tare_${which}_file`).files[0];
  if (!file) return null;
  const text = await file.text();
  const lines = text.replace(/^\uFEFF/, '').split(/\r\n|\n|\r/).map((l) => l.trim());
  const at = lines.findIndex((l) => l && !l.startsWith('#'));
  const what = `${TARE_NAME[which]} (${file.name})`;
  if (at < 0) throw new Error(`${what}: empty file (expected a header line time,fx,fy,mz and rows)`);
  const header = lines[at].split(',').map((s) => s.trim().replace(/^"(.*)"$/, '$1').toLowerCase());
  const missing = TARE_HEADER.filter((c) => !header.includes(c));
  if (missing.length)
    throw new Error(`${what}, line ${at + 1}: the header line "${lines[at]}" lacks ${missing.join(', ')} (expected time,fx,fy,mz)`);
  const rows = lines.slice(at + 1).filter((l) => l && !l.startsWith('#'));
  if (!rows.length) throw new Error(`${what}: no samples after the header line`);
  const time = header.indexOf('time');
  const t0 = Number(rows[0].split(',')[time]), t1 = Number(rows[rows.length - 1].split(',')[time]);
  return {text, info: `${rows.length} sample${rows.length === 1 ? '' : 's'}, time ${sig(t0)} – ${sig(t1)} ${$('unit_time').value}`};
}

async function describeTareFile(which) {
  const info = $(`tare_${which}_info`);
  info.classList.remove('bad');
  try {
    const tare = await readTareFile(which);
    info.textContent = tare ? tare.info : '';
  } catch (e) {
    info.textContent = e.message;
    info.classList.add('bad');
  }
}

// ---------- adding and deleting runs ----------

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
  const units = {time: $('unit_time').value, force: $('unit_force').value, torque: $('unit_torque').value};
  const body = {
    kind: $('run_kind').value,
    hhc: parseHhc($('run_hhc').value),
    reduction: {record: {units, csv: await file.text()}},
  };
  for (const which of ['before', 'after']) {
    const tare = await readTareFile(which);  // a tare record has no pulse or angle: units and samples only
    if (tare) body.reduction['tare_' + which] = {units: {...units}, csv: tare.text};
  }
  const cam = $('run_cam').value.trim();
  if (cam) body.cam_id = cam;
  const calibration = $('run_calibration').value;
  if (calibration) body.reduction.calibration = calibration;
  await call('POST', current.links.runs, body);
  // Each run states its own record, tares and cam: none carries over to the next run by accident.
  for (const id of ['run_file', 'tare_before_file', 'tare_after_file', 'run_cam']) $(id).value = '';
  for (const id of ['tare_before_info', 'tare_after_info']) $(id).textContent = '';
  await show(current.id);
  await loadList(true);
}

// The campaign list's run count for the campaign shown, in place (the pages loaded stay loaded).
function updateListCount(c) {
  const tr = [...$('campaign_list').tBodies[0].rows].find((row) => row.dataset.id === c.id);
  if (tr) tr.cells[2].textContent = String(c.runs.length);
}

// Removes the selected run after a confirm() naming it; then the campaign is shown afresh (runs, z, the
// charts; an identification shown is dropped, it may have used the run).
async function deleteRun() {
  if (!current || !selectedRun) return;
  const r = current.runs.find((x) => x.id === selectedRun);
  if (!r) return;
  const i = current.runs.indexOf(r);
  const what = `run ${runName(r, i)}, id ${r.id}`;
  if (!confirm(`Delete ${what} from campaign "${current.name}"?\n\n` +
               'It is gone from the campaign and from its identification; the cams it names stay stored.')) return;
  const campaignId = current.id;
  try {
    await call('DELETE', `${current.links.runs}/${r.id}`);
  } catch (e) {
    // Removed already (another page, another user): show what is stored now, then say so.
    if (e.problem && e.problem.status === 404 && current && current.id === campaignId) {
      await show(campaignId).catch(() => {});
      updateListCount(current);
    }
    throw e;
  }
  ++detailSeq;  // a run detail still on its way is for the run just removed
  selectedRun = null;
  runDetail = null;
  $('run_detail').hidden = true;
  await show(campaignId);
  updateListCount(current);
}

function init() {
  $('add_run').addEventListener('click', () => guarded(addRun, $('add_run')));
  $('run_delete').addEventListener('click', () => guarded(deleteRun, $('run_delete'), $('add_run')));
  for (const which of ['before', 'after']) $(`tare_${which}_file`).addEventListener('change', () => describeTareFile(which));
  $('unit_time').addEventListener('change', () => { for (const which of ['before', 'after']) describeTareFile(which); });
  $('more').addEventListener('click', () => guarded(() => loadList(false), $('more')));
  $('create').addEventListener('click', () => guarded(create, $('create')));
  $('identify').addEventListener('click', () => guarded(() => identify(false), $('identify'), $('order_next')));
  $('order_next').addEventListener('click', () => guarded(() => identify(true), $('identify'), $('order_next')));
  $('order_perturbation').addEventListener('click', () => guarded(orderPerturbation, $('order_perturbation')));
  $('order_confirmation').addEventListener('click', () => guarded(orderConfirmation, $('order_confirmation')));
  $('conf_harmonic').addEventListener('change', refreshConfirmation);
  for (const f of ['conf_phase', 'conf_amplitudes']) $(f).addEventListener('input', refreshConfirmationSoon);
  $('z_run').addEventListener('change', () => { if (current) drawZPlot(); });
  $('harm_channel').addEventListener('change', drawHarmonics);
  $('token').addEventListener('change', () => guarded(async () => { await loadList(true); await loadCalibrations(); }));
  $('cal_create').addEventListener('click', () => guarded(createCalibration, $('cal_create')));
  $('cal_close').addEventListener('click', closeCalibration);
  $('cal_axis').addEventListener('change', drawCalibrationTable);
  for (const axis of AXES) $('cal_file_' + axis).addEventListener('change', () => describeCalibrationFile(axis));
  guarded(async () => {
    await loadList(true);
    await loadCalibrations();
    const hash = location.hash.slice(1);
    if (/^[0-9A-Z]{26}$/.test(hash)) await show(hash);
  });
}

init();
