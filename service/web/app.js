// The cyclo web form: builds the same JSON documents as the CLI, calls the service, draws the
// results as inline SVG. No libraries; everything here is served by cyclo-service itself.
'use strict';

// $, SVG_NS, ProblemError and call() come from common.js.

// ---------- fields, validation, messages ----------

function numberField(id) {
  const el = $(id);
  const v = el.value.trim();
  return v === '' ? undefined : Number(v);
}

function messageFor(el) {
  let m = el.parentElement.querySelector(':scope > .msg');
  if (!m) {
    m = document.createElement('div');
    m.className = 'msg';
    el.insertAdjacentElement('afterend', m);
  }
  return m;
}

function setMessage(el, text) {
  el.classList.toggle('invalid', Boolean(text));
  el.setAttribute('aria-invalid', text ? 'true' : 'false');
  messageFor(el).textContent = text || '';
}

function clearMessages() {
  document.querySelectorAll('.invalid').forEach((el) => el.classList.remove('invalid'));
  document.querySelectorAll('.msg').forEach((m) => { m.textContent = ''; });
  const b = $('banner');
  b.hidden = true;
  b.textContent = '';
}

function showBanner(text) {
  const b = $('banner');
  b.textContent = text;
  b.hidden = false;
}

// Checks one input against its min/max/integer attributes; returns a message or ''.
function checkInput(el) {
  if (el.type !== 'number') return '';
  const v = el.value.trim();
  if (v === '') return el.dataset.required !== undefined ? 'required' : '';
  const x = Number(v);
  if (!Number.isFinite(x)) return 'enter a number';
  if (el.dataset.integer !== undefined && !Number.isInteger(x)) return 'enter a whole number';
  const lo = el.min === '' ? -Infinity : Number(el.min);
  const hi = el.max === '' ? Infinity : Number(el.max);
  if (x < lo || x > hi) return 'must be between ' + el.min + ' and ' + el.max;
  return '';
}

function parseHarmonics(text) {
  const parts = text.split(',').map((s) => s.trim()).filter((s) => s !== '');
  const out = parts.map(Number);
  if (out.length === 0 || out.some((n) => !Number.isInteger(n) || n < 1 || n > 64)) return null;
  if (new Set(out).size !== out.length) return null;
  return out;
}

function validate(scope) {
  let ok = true;
  scope.querySelectorAll('input[type=number]').forEach((el) => {
    if (el.closest('[hidden]')) return;
    const m = checkInput(el);
    setMessage(el, m);
    if (m) ok = false;
  });
  const seen = new Set();
  document.querySelectorAll('#hhc_table input[data-col=harmonic]').forEach((el) => {
    const n = Number(el.value);
    if (seen.has(n)) { setMessage(el, 'each harmonic at most once'); ok = false; }
    seen.add(n);
  });
  const hEl = $('opt_harmonics');
  if (!hEl.closest('[hidden]') && scope.contains(hEl)) {
    const bad = parseHarmonics(hEl.value) === null;
    setMessage(hEl, bad ? 'whole numbers 1 to 64, comma-separated, each once' : '');
    if (bad) ok = false;
  }
  if (!ok) showBanner('Some fields need attention (marked in red).');
  return ok;
}

// A problem's JSON pointer names a field of the request; find the input that holds it (or the
// nearest enclosing one) and put the message there.
function inputForPointer(pointer) {
  if (pointer === undefined || pointer === null) return null;
  let p = pointer;
  for (;;) {
    const el = document.querySelector('[data-pointer="' + CSS.escape(p) + '"]')
      || document.querySelector('[data-for-pointer="' + CSS.escape(p) + '"]');
    if (el) return el;
    if (p === '') return null;
    p = p.slice(0, p.lastIndexOf('/'));
  }
}

function showProblem(err) {
  const pr = err.problem || {detail: String(err)};
  const entries = Array.isArray(pr.errors) && pr.errors.length ? pr.errors
    : [{pointer: pr.pointer, message: pr.detail}];
  let placed = false;
  for (const e of entries) {
    const el = inputForPointer(e.pointer);
    const text = e.message || pr.detail || pr.title;
    if (!el) continue;
    if (el.classList.contains('msg')) el.textContent = text; else setMessage(el, text);
    placed = true;
  }
  if (pr.report && Array.isArray(pr.report.checks)) renderChecks(pr.report.checks);
  showBanner((pr.title ? pr.title + ': ' : '') + (pr.detail || 'request failed') + (placed ? ' (see the marked field)' : ''));
}

// ---------- the documents ----------

function hhcRows() {
  return [...document.querySelectorAll('#hhc_table tbody tr')].map((tr) => {
    const get = (c) => tr.querySelector('input[data-col=' + c + ']').value.trim();
    const h = {harmonic: Number(get('harmonic')), amplitude_deg: Number(get('amplitude'))};
    if (get('phase') !== '') h.phase_deg = Number(get('phase'));
    return h;
  });
}

function renumberHhc() {
  document.querySelectorAll('#hhc_table tbody tr').forEach((tr, i) => {
    tr.querySelector('input[data-col=harmonic]').dataset.pointer = '/hhc/' + i + '/harmonic';
    tr.querySelector('input[data-col=amplitude]').dataset.pointer = '/hhc/' + i + '/amplitude_deg';
    tr.querySelector('input[data-col=phase]').dataset.pointer = '/hhc/' + i + '/phase_deg';
  });
}

function addHhcRow(h = {harmonic: 3, amplitude_deg: 1, phase_deg: 0}) {
  const tr = document.createElement('tr');
  const cell = (col, value, attrs) => {
    const td = document.createElement('td');
    const input = document.createElement('input');
    input.type = 'number';
    input.step = 'any';
    input.dataset.col = col;
    input.value = value;
    for (const [k, v] of Object.entries(attrs)) input.setAttribute(k, v);
    td.appendChild(input);
    tr.appendChild(td);
  };
  cell('harmonic', h.harmonic, {min: 1, max: 64, step: 1, 'data-integer': ''});
  cell('amplitude', round(h.amplitude_deg, 4), {min: 0, max: 30});
  cell('phase', round(h.phase_deg || 0, 3), {min: -3600, max: 3600});
  const td = document.createElement('td');
  const rm = document.createElement('button');
  rm.type = 'button';
  rm.textContent = 'remove';
  rm.className = 'small';
  rm.addEventListener('click', () => { tr.remove(); renumberHhc(); invalidate(); });
  td.appendChild(rm);
  tr.appendChild(td);
  $('hhc_table').querySelector('tbody').appendChild(tr);
  renumberHhc();
}

function rotorCase() {
  const doc = {
    operating_point: {rpm: numberField('rpm'), pitch: {amplitude_deg: numberField('amplitude_deg'),
                                                      phase_deg: numberField('phase_deg')}},
    rotor: {radius_m: numberField('radius_m'), span_m: numberField('span_m'), chord_m: numberField('chord_m'),
            blade_count: numberField('blade_count')},
  };
  return JSON.parse(JSON.stringify(doc));  // drops the members left empty
}

function camOptions() {
  return JSON.parse(JSON.stringify({
    bearing_od_mm: numberField('bearing_od_mm'), clearance_mm: numberField('clearance_mm'),
    groove_depth_mm: numberField('groove_depth_mm'), plate_thickness_mm: numberField('plate_thickness_mm'),
    bolts: {count: numberField('bolt_count')},
  }));
}

function camRequest() {
  return {...rotorCase(), hhc: hhcRows(), cam: camOptions()};
}

// ---------- progress ----------

let busyCount = 0;
function busy(on, text) {
  busyCount += on ? 1 : -1;
  const p = $('progress');
  p.hidden = busyCount <= 0;
  if (text) $('progress_text').textContent = text;
  document.querySelectorAll('form button').forEach((b) => { b.disabled = busyCount > 0 || (b.id === 'order' && !predicted); });
  $('form').setAttribute('aria-busy', busyCount > 0 ? 'true' : 'false');
}

// ---------- drawing ----------

function round(x, digits) { const f = 10 ** digits; return Math.round(x * f) / f; }

function svgEl(name, attrs, parent) {
  const e = document.createElementNS(SVG_NS, name);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

function niceTicks(lo, hi, count) {
  const span = hi - lo || 1;
  const step0 = span / count;
  const mag = 10 ** Math.floor(Math.log10(step0));
  const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= step0);
  const ticks = [];
  for (let t = Math.ceil(lo / step) * step; t <= hi + 1e-9 * span; t += step) ticks.push(round(t, 10));
  return ticks;
}

function frame(host, title, xlabel, ylabel) {
  host.textContent = '';
  const W = 560, H = 260, m = {l: 56, r: 12, t: 14, b: 38};
  const svg = svgEl('svg', {viewBox: `0 0 ${W} ${H}`, role: 'img', 'aria-label': title, class: 'chart'}, host);
  svgEl('title', {}, svg).textContent = title;
  const t = svgEl('text', {x: m.l + (W - m.l - m.r) / 2, y: H - 6, 'text-anchor': 'middle', class: 'axis-label'}, svg);
  t.textContent = xlabel;
  const y = svgEl('text', {x: 12, y: m.t + (H - m.t - m.b) / 2, 'text-anchor': 'middle', class: 'axis-label',
                           transform: `rotate(-90 12 ${m.t + (H - m.t - m.b) / 2})`}, svg);
  y.textContent = ylabel;
  return {svg, W, H, m, pw: W - m.l - m.r, ph: H - m.t - m.b};
}

function yAxis(f, lo, hi) {
  const sy = (v) => f.m.t + f.ph * (1 - (v - lo) / (hi - lo));
  for (const t of niceTicks(lo, hi, 5)) {
    svgEl('line', {x1: f.m.l, x2: f.m.l + f.pw, y1: sy(t), y2: sy(t), class: 'grid'}, f.svg);
    const l = svgEl('text', {x: f.m.l - 6, y: sy(t) + 4, 'text-anchor': 'end', class: 'tick'}, f.svg);
    l.textContent = String(t);
  }
  return sy;
}

function legend(f, items) {
  items.forEach(([label, cls], i) => {
    const x = f.m.l + f.pw - 150, y = f.m.t + 8 + 16 * i;
    svgEl('rect', {x, y: y - 8, width: 12, height: 10, class: cls}, f.svg);
    svgEl('text', {x: x + 18, y: y + 1, class: 'tick'}, f.svg).textContent = label;
  });
}

// Bars of |C_T,n| = hypot(ctx_n, cty_n), the amplitude of the n-th hub force harmonic.
function drawBars(host, base, hhc) {
  const amp = (r) => r.harmonics.ctx.map((h, i) => Math.hypot(h.amplitude, r.harmonics.cty[i].amplitude));
  const a = amp(base), b = amp(hhc);
  const n = a.length;
  const hi = Math.max(1e-12, ...a, ...b) * 1.1;
  const f = frame(host, 'Hub force harmonic amplitudes, baseline and with HHC', 'harmonic n (per revolution)', '|C_T,n|');
  const sy = yAxis(f, 0, hi);
  const slot = f.pw / n, bw = slot * 0.36;
  for (let i = 0; i < n; ++i) {
    const x = f.m.l + slot * i + slot * 0.14;
    svgEl('rect', {x, y: sy(a[i]), width: bw, height: f.m.t + f.ph - sy(a[i]), class: 'bar-base'}, f.svg)
      .appendChild(svgEl('title')).textContent = `n=${i + 1} baseline ${a[i].toExponential(3)}`;
    svgEl('rect', {x: x + bw, y: sy(b[i]), width: bw, height: f.m.t + f.ph - sy(b[i]), class: 'bar-hhc'}, f.svg)
      .appendChild(svgEl('title')).textContent = `n=${i + 1} HHC ${b[i].toExponential(3)}`;
    const l = svgEl('text', {x: x + bw, y: f.m.t + f.ph + 14, 'text-anchor': 'middle', class: 'tick'}, f.svg);
    l.textContent = String(i + 1);
  }
  legend(f, [['baseline', 'bar-base'], ['with HHC', 'bar-hhc']]);
}

function polyline(f, xs, ys, sx, sy, cls) {
  const pts = xs.map((x, i) => `${sx(x).toFixed(1)},${sy(ys[i]).toFixed(1)}`).join(' ');
  return svgEl('polyline', {points: pts, class: cls, fill: 'none'}, f.svg);
}

function drawPitch(host, base, hhc) {
  const xs = hhc.time_history.azimuth_deg;
  const yb = base.time_history.blade.theta_deg, yh = hhc.time_history.blade.theta_deg;
  const lo = Math.min(...yb, ...yh), hi = Math.max(...yb, ...yh);
  const pad = (hi - lo) * 0.08 || 1;
  const f = frame(host, 'Blade pitch against azimuth', 'azimuth psi (deg)', 'pitch theta (deg)');
  const sy = yAxis(f, lo - pad, hi + pad);
  const sx = (x) => f.m.l + f.pw * x / 360;
  for (const t of [0, 90, 180, 270, 360]) {
    const l = svgEl('text', {x: sx(t), y: f.m.t + f.ph + 14, 'text-anchor': 'middle', class: 'tick'}, f.svg);
    l.textContent = String(t);
  }
  polyline(f, base.time_history.azimuth_deg, yb, sx, sy, 'line-base');
  polyline(f, xs, yh, sx, sy, 'line-hhc');
  legend(f, [['baseline', 'bar-base'], ['with HHC', 'bar-hhc']]);
}

function pct(a, b) { return a === 0 ? '—' : ((b / a - 1) * 100).toFixed(1) + ' %'; }

function drawSummary(base, hhc) {
  const rows = [
    ['', 'baseline', 'with HHC', 'change'],
    ['thrust (N)', base.mean.thrust_n, hhc.mean.thrust_n],
    ['power (W)', base.mean.power_w, hhc.mean.power_w],
    ['power loading (N/W)', base.mean.power_loading_n_per_w, hhc.mean.power_loading_n_per_w],
    ['vibration V = sqrt(J)', base.vibration.v, hhc.vibration.v],
  ];
  const t = $('summary');
  t.textContent = '';
  rows.forEach((r, i) => {
    const tr = t.insertRow();
    const cells = i === 0 ? r : [r[0], r[1].toPrecision(4), r[2].toPrecision(4), pct(r[1], r[2])];
    cells.forEach((c) => { const td = document.createElement(i === 0 ? 'th' : 'td'); td.textContent = c; tr.appendChild(td); });
    if (i > 0) tr.dataset.quantity = r[0];
  });
}

function showSvgDocument(host, text) {
  host.textContent = '';
  const doc = new DOMParser().parseFromString(text, 'image/svg+xml');
  const root = doc.documentElement;
  if (root.nodeName.toLowerCase() !== 'svg') { host.textContent = 'no preview'; return; }
  root.querySelectorAll('script').forEach((s) => s.remove());
  root.removeAttribute('width');
  root.removeAttribute('height');
  host.appendChild(document.importNode(root, true));
}

function renderChecks(checks) {
  const ul = $('checks');
  ul.textContent = '';
  for (const c of checks || []) {
    const li = document.createElement('li');
    li.className = c.passed === false ? 'fail' : (c.severity === 'warning' ? 'warn' : 'ok');
    const value = typeof c.value === 'number' ? ' ' + round(c.value, 3) + (c.unit ? ' ' + c.unit : '') : '';
    li.textContent = (c.passed === false ? '✗ ' : '✓ ') + c.name + value + (c.advice ? ' — ' + c.advice : '');
    ul.appendChild(li);
  }
}

// ---------- actions ----------

let predicted = false;
function invalidate() {
  predicted = false;
  $('order').disabled = true;
}

async function predict() {
  clearMessages();
  if (!validate($('form'))) return;
  busy(true, 'Evaluating the rotor model…');
  try {
    const rc = rotorCase();
    const withHistory = (doc) => ({...doc, model: {time_history: true}});
    const [base, hhc] = await Promise.all([
      call('POST', '/v1/performance', withHistory({...rc, hhc: []})),
      call('POST', '/v1/performance', withHistory({...rc, hhc: hhcRows()})),
    ]);
    $('prediction').hidden = false;
    drawSummary(base, hhc);
    drawBars($('bars'), base, hhc);
    drawPitch($('pitch_plot'), base, hhc);
    $('progress_text').textContent = 'Cutting the groove preview…';
    const preview = await call('POST', '/v1/cam-previews', camRequest());
    showSvgDocument($('groove'), preview.preview_svg);
    const checks = preview.manifest && preview.manifest.checks;
    renderChecks(Array.isArray(checks) ? checks : (checks && checks.checks) || []);
    const failed = (Array.isArray(checks) ? checks : (checks && checks.checks) || []).filter((c) => c.passed === false);
    predicted = failed.length === 0;
    if (!predicted) showBanner('The cam fails ' + failed.length + ' check(s); change the marked settings before ordering.');
  } catch (e) {
    showProblem(e);
  } finally {
    busy(false);
  }
}

async function order() {
  clearMessages();
  if (!validate($('form'))) return;
  busy(true, 'Generating and storing the cam…');
  try {
    const cam = await call('POST', '/v1/cams', camRequest());
    $('ordered').hidden = false;
    $('ordered_id').textContent = 'Cam ' + cam.id + ' ordered ' + cam.created_at + '.';
    $('dl_stl').href = cam.links.stl;
    $('dl_dxf').href = cam.links.dxf;
    $('dl_svg').href = cam.links.preview;
    await loadCams(true);
  } catch (e) {
    showProblem(e);
  } finally {
    busy(false);
  }
}

let nextCursor = null;
async function loadCams(reset) {
  try {
    const url = '/v1/cams?limit=10' + (!reset && nextCursor ? '&cursor=' + encodeURIComponent(nextCursor) : '');
    const page = await call('GET', url);
    const body = $('cam_list').querySelector('tbody');
    if (reset) body.textContent = '';
    for (const c of page.items) {
      const tr = body.insertRow();
      tr.dataset.id = c.id;
      tr.insertCell().textContent = c.created_at.replace('T', ' ').replace(/\.\d+Z$/, ' UTC');
      tr.insertCell().textContent = c.id;
      const files = tr.insertCell();
      for (const [label, href] of [['STL', c.links.stl], ['DXF', c.links.dxf], ['SVG', c.links.preview]]) {
        const a = document.createElement('a');
        a.href = href;
        a.textContent = label;
        if (label !== 'SVG') a.setAttribute('download', '');
        files.appendChild(a);
        files.appendChild(document.createTextNode(' '));
      }
    }
    nextCursor = page.next_cursor;
    $('more').hidden = !nextCursor;
  } catch (e) {
    if (e.problem && (e.problem.status === 401 || e.problem.status === 403)) {
      $('past').querySelector('tbody').textContent = '';
      return;  // the list needs a token; it loads after one is entered
    }
    showProblem(e);
  }
}

// Optimisation: the request and the result's shape are those of the optimisation operation.
const OPT_METHODS = [['single_step', 'single step (HHC loop, pseudo-inverse)'], ['ipopt', 'interior point (Ipopt)'],
                     ['nlopt', 'NLopt (SLSQP)']];

function optimisationRequest() {
  return {...rotorCase(), optimisation: {method: $('opt_method').value, harmonics: parseHarmonics($('opt_harmonics').value),
                                          max_amplitude_deg: numberField('opt_max_amplitude')}};
}

function optimisedInputs(result) {
  const r = result.optimisation || result;
  return r.hhc || (r.pitch && r.pitch.hhc) || (r.optimised && r.optimised.pitch && r.optimised.pitch.hhc) || [];
}

async function optimise() {
  clearMessages();
  if (!validate($('form'))) return;
  busy(true, 'Optimising the HHC inputs…');
  try {
    const result = await call('POST', '/v1/optimisations', optimisationRequest());
    const inputs = optimisedInputs(result);
    $('hhc_table').querySelector('tbody').textContent = '';
    for (const h of inputs) addHhcRow(h);
    invalidate();
  } catch (e) {
    showProblem(e);
    return;
  } finally {
    busy(false);
  }
  await predict();
}

function init() {
  for (const [v, label] of OPT_METHODS) {
    const o = document.createElement('option');
    o.value = v;
    o.textContent = label;
    $('opt_method').appendChild(o);
  }
  addHhcRow({harmonic: 3, amplitude_deg: 2, phase_deg: 10});
  document.querySelectorAll('input[name=hhc_mode]').forEach((r) => r.addEventListener('change', () => {
    $('optimise_box').hidden = document.querySelector('input[name=hhc_mode]:checked').value !== 'optimise';
  }));
  $('form').addEventListener('input', (ev) => {
    if (ev.target.id !== 'token') invalidate();
    if (ev.target.matches('input[type=number]')) setMessage(ev.target, checkInput(ev.target));
  });
  $('form').addEventListener('submit', (ev) => { ev.preventDefault(); predict(); });
  $('order').addEventListener('click', order);
  $('optimise').addEventListener('click', optimise);
  $('add_hhc').addEventListener('click', () => {
    const used = new Set(hhcRows().map((h) => h.harmonic));
    let n = 1;
    while (used.has(n)) ++n;
    addHhcRow({harmonic: n, amplitude_deg: 0, phase_deg: 0});
    invalidate();
  });
  $('more').addEventListener('click', () => loadCams(false));
  $('token').addEventListener('change', () => loadCams(true));
  loadCams(true);
}

init();
