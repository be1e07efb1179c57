// The cam form: builds the same JSON documents as the CLI (every field explicit, the contract's default for an
// empty one), predicts the schedule's performance and vibration with and without HHC, previews and checks the
// groove, finds HHC inputs by an optimisation (its status, message, linear prediction, constraints and
// weights shown), orders the cam, and keeps the cam panel to the cam of the inputs on screen. Past cams can
// be reopened in the form, viewed in 3D, and compared with each other and with this page's predictions.
// The aerodynamics choice (attached, or an aerofoil table quasi-steady or with dynamic stall) goes into the
// request's model and rotor.aerofoil; a table model's prediction adds blade 1's C_L loop on the static table.
import {$, el, cell, headCell, link, useTokenField, status, act} from './common.js';
import {call, fetchBytes, problemText} from './lib/api.js';
import {bindLimits, bindOne, readNumber, readList, readField, setError, clearErrors, specOf, rangeText} from './lib/forms.js';
import {loadContract, schemaAt} from './lib/contract.js';
import {Chart, draw, extent, svgEl, tip} from './lib/charts.js';
import {exportButtons} from './lib/files.js';
import {isNum, sig, expo, fixed, pct, shortTime} from './lib/format.js';
import {parseStl, volume} from './lib/stl.js';
import {PartView} from './lib/view3d.js';

const state = {
  ready: false,       // the contract's limits are on the fields
  predicted: null,    // {key, request, base, hhc, preview, failed}
  predicting: false,
  ordered: null,      // {key, cam}: the cam of the inputs with this key (ordered or reopened here)
  lastCam: null,      // the last cam ordered here, whatever its inputs
  extras: null,       // members of a reopened cam's request that the form has no field for
  predictions: [],    // this page's predictions, for comparing
  cams: new Map(),    // id -> stored cam document (the pages of the list loaded)
  picked: new Set(),  // 'p:N' (prediction N) and 'c:ID' (a stored cam) to compare
  nextCursor: null,
  part: null,         // the PartView
  partCam: null,
};

// The aerodynamics the form offers (MODEL 4, 11.1, 11.2), each only where the contract's enum of
// model.aerodynamics has it. "attached" sends no model member: the service's default, the attached-flow model.
const AERO_CHOICES = [['attached', 'attached flow, no table'], ['quasi_steady_table', 'table, quasi-steady'],
                      ['dynamic_stall', 'table with dynamic stall'], ['vortex', 'vortex wake (2D, a job of seconds)']];
// The vortex model's settings the form offers (model.vortex), and the flow pictures it asks for.
const VX_FIELDS = [['vx_steps', 'steps_per_revolution'], ['vx_min_revs', 'min_revolutions'], ['vx_max_revs', 'max_revolutions']];
const FLOW_FRAMES = 8;
const DS_FORMULATIONS = [['hgm', 'HGM (UnsteadyAero UAMod 4)'], ['hgm_vortex', 'HGM with vortex lift (UAMod 5)'], ['oye', 'Øye (UAMod 6)']];
const DS_FST = [['monotone', 'monotone: stays 0 once it reaches 0'], ['openfast', 'as OpenFAST v4.0.5 builds it']];
const DS_FIELDS = [['ds_T_f0', 'T_f0'], ['ds_T_p', 'T_p'], ['ds_T_V0', 'T_V0'], ['ds_T_VL', 'T_VL']];
const LIFT_STEP_DEG = 0.5;  // the static curve's angle step

const FIELD_IDS = ['rpm', 'amplitude_deg', 'phase_deg', 'radius_m', 'span_m', 'chord_m', 'blade_count', 'air_pressure_pa', 'air_temperature_k',
                   'bearing_od_mm', 'clearance_mm', 'groove_depth_mm', 'plate_thickness_mm', 'bolt_count'];

// ---------- the request ----------

function hhcRowsEls() { return [...document.querySelectorAll('#hhc_table tbody tr')]; }

// The form as a cam request: {ok, request}; with mark, each field's error is shown beside it.
function buildRequest({mark = false} = {}) {
  let ok = true;
  const v = (elm) => {
    const r = readNumber(elm);
    if (mark) setError(elm, r.error || '');
    if (r.error) ok = false;
    return r.value;
  };
  const f = (id) => v($(id));
  const hhc = [];
  const seen = new Map();
  for (const tr of hhcRowsEls()) {
    const get = (c) => tr.querySelector(`input[data-col=${c}]`);
    const h = {harmonic: v(get('harmonic')), amplitude_deg: v(get('amplitude')), phase_deg: v(get('phase'))};
    if (isNum(h.harmonic)) {
      if (seen.has(h.harmonic)) {
        if (mark) setError(get('harmonic'), `${h.harmonic}/Rev is in the table already (row ${seen.get(h.harmonic) + 1})`);
        ok = false;
      }
      seen.set(h.harmonic, hhc.length);
    }
    hhc.push(h);
  }
  const form = {
    operating_point: {rpm: f('rpm'), pitch: {amplitude_deg: f('amplitude_deg'), phase_deg: f('phase_deg')}},
    rotor: {radius_m: f('radius_m'), span_m: f('span_m'), chord_m: f('chord_m'), blade_count: f('blade_count')},
    air: {pressure_pa: f('air_pressure_pa'), temperature_k: f('air_temperature_k')},
    hhc,
    cam: {bearing_od_mm: f('bearing_od_mm'), clearance_mm: f('clearance_mm'), groove_depth_mm: f('groove_depth_mm'),
          plate_thickness_mm: f('plate_thickness_mm'), bolts: {count: f('bolt_count')}},
  };
  const aero = $('aero_model').value;
  if (aero && aero !== 'attached') {
    form.model = {aerodynamics: aero};
    if ($('aerofoil').value && aero !== 'vortex') form.rotor.aerofoil = $('aerofoil').value;
    if (aero === 'vortex') {
      form.model.vortex = {flow_frames: FLOW_FRAMES};
      for (const [id, member] of VX_FIELDS) form.model.vortex[member] = f(id);
    }
    if (aero === 'dynamic_stall') {
      form.model.dynamic_stall = {formulation: $('ds_formulation').value, f_st: $('ds_f_st').value};
      for (const [id, member] of DS_FIELDS) form.model.dynamic_stall[member] = f(id);
    }
  }
  const request = JSON.parse(JSON.stringify(state.extras ? merge(structuredClone(state.extras), form) : form));
  return {ok, request};
}

// b over a, member by member (b's arrays replace a's).
function merge(a, b) {
  for (const [k, v] of Object.entries(b)) {
    if (v && typeof v === 'object' && !Array.isArray(v) && a[k] && typeof a[k] === 'object' && !Array.isArray(a[k])) merge(a[k], v);
    else a[k] = v;
  }
  return a;
}

function currentKey() {
  const {ok, request} = buildRequest();
  return ok ? JSON.stringify(request) : null;
}

const caseOf = (request) => { const {cam, hhc, ...rest} = request; return rest; };

// ---------- HHC table ----------

function renumberHhc() {
  hhcRowsEls().forEach((tr, i) => {
    const set = (col, member, what) => {
      const input = tr.querySelector(`input[data-col=${col}]`);
      input.dataset.pointer = `/hhc/${i}/${member}`;
      input.setAttribute('aria-label', `HHC row ${i + 1}: ${what}`);
    };
    set('harmonic', 'harmonic', 'harmonic number per revolution');
    set('amplitude', 'amplitude_deg', 'amplitude in degrees');
    set('phase', 'phase_deg', 'phase in degrees');
    tr.querySelector('button').setAttribute('aria-label', `remove HHC row ${i + 1}`);
  });
  $('hhc_none').hidden = hhcRowsEls().length > 0;
  $('hhc_table').hidden = hhcRowsEls().length === 0;
}

function addHhcRow(h = {harmonic: 3, amplitude_deg: 1, phase_deg: 0}) {
  const tr = document.createElement('tr');
  const input = (col, value, member) => {
    const i = el('input', {type: 'text', dataset: {col, pointer: `/hhc/0/${member}`, hint: 'none'}});
    i.value = value === undefined || value === null ? '' : String(value);
    if (col !== 'phase') i.dataset.required = '';
    tr.appendChild(el('td', {}, i));
    return i;
  };
  const inputs = [input('harmonic', h.harmonic, 'harmonic'), input('amplitude', h.amplitude_deg, 'amplitude_deg'),
                  input('phase', h.phase_deg, 'phase_deg')];
  const rm = el('button', {type: 'button', class: 'small remove', text: '✕'});
  rm.addEventListener('click', () => { tr.remove(); renumberHhc(); changed(); });
  tr.appendChild(el('td', {}, rm));
  $('hhc_table').tBodies[0].appendChild(tr);
  renumberHhc();
  return Promise.all(inputs.map((i) => bindOne(i).catch(() => {}))).then(() => {
    for (const i of inputs) i.title = rangeText(specOf(i));
  });
}

async function setHhcRows(list) {
  $('hhc_table').tBodies[0].textContent = '';
  await Promise.all(list.map((h) => addHhcRow(h)));
}

// ---------- state shown: the order button, stale prediction, the cam panel ----------

function changed() {
  refresh();
}

function refresh() {
  const key = currentKey();
  const p = state.predicted;
  const fresh = p && key !== null && p.key === key;
  const canOrder = state.ready && fresh && !p.failed.length && !state.predicting;
  $('order').disabled = !canOrder;
  $('order_why').textContent = !state.ready ? 'Loading the service\'s field limits…'
    : key === null ? 'Correct the marked fields, then predict.'
    : !p || !fresh ? 'Predict first: a cam is ordered once its prediction and checks are shown for these inputs.'
    : p.failed.length ? `The cam fails ${p.failed.length} check${p.failed.length > 1 ? 's' : ''} (see the checks): change the inputs they name, then predict again.`
    : 'Ready: the prediction and checks shown are for these inputs.';
  $('predict').disabled = !state.ready || state.predicting;
  $('optimise').disabled = !state.ready || state.predicting;
  $('prediction').classList.toggle('stale', Boolean(p) && !fresh);
  $('prediction_for').textContent = !p ? '' : fresh ? 'For the inputs in the form.'
    : 'For earlier inputs: the form has changed since. Predict again before ordering.';
  renderOrdered(key);
  renderCompareButton();
}

function renderOrdered(key = currentKey()) {
  const o = state.ordered;
  const current = o && key !== null && o.key === key;
  $('ordered').classList.toggle('has-cam', Boolean(current));
  $('ordered_links').hidden = !current;
  $('ordered_id').hidden = !current;
  if (current) {
    const c = o.cam;
    $('ordered_state').textContent = o.reopened ? 'The stored cam whose inputs the form now holds:' : 'The cam of the inputs in the form:';
    $('ordered_id').textContent = `Cam ${c.id}, ordered ${shortTime(c.created_at)}.`;
    $('ordered').dataset.cam = c.id;
    $('dl_stl').href = c.links.stl;
    // A 3MF for every cam with a mesh (the link is absent for a draft whose outlines cross).
    $('dl_3mf').hidden = !c.links['3mf'];
    if (c.links['3mf']) $('dl_3mf').href = c.links['3mf']; else $('dl_3mf').removeAttribute('href');
    $('dl_dxf').href = c.links.dxf;
    $('dl_svg').href = c.links.preview;
    $('dl_departure').href = c.links.departure;
    $('dl_loads').hidden = !c.links.loads;  // none for a cam stored before manifests carried the loads
    if (c.links.loads) $('dl_loads').href = c.links.loads; else $('dl_loads').removeAttribute('href');
  } else {
    delete $('ordered').dataset.cam;
    for (const id of ['dl_stl', 'dl_3mf', 'dl_dxf', 'dl_svg', 'dl_departure', 'dl_loads']) $(id).removeAttribute('href');
    $('dl_3mf').hidden = true;
    $('dl_loads').hidden = true;
    const last = state.lastCam;
    $('ordered_state').textContent = 'No cam for the current inputs yet: predict, look at the checks, then order.' +
      (last ? ` The last cam ordered here (${last.id}) was for other inputs; it is under Past cams.` : '');
  }
}

// ---------- predict ----------

function fieldsProblem(where) {
  const bad = document.querySelector('#form .invalid');
  status(where, 'Some fields need attention: each says what it takes.', 'bad');
  if (bad) { bad.scrollIntoView({block: 'center'}); bad.focus({preventScroll: true}); }
}

async function predict() {
  clearErrors($('form'));
  const {ok, request} = buildRequest({mark: true});
  if (!ok) { fieldsProblem($('status')); return; }
  const key = JSON.stringify(request);
  state.predicting = true;
  refresh();
  await act(async () => {
    const rc = caseOf(request);
    const withHistory = (doc) => ({...doc, model: {...(doc.model || {}), time_history: true}});
    status($('status'), 'Evaluating the rotor model…', 'busy');
    const vortex = request.model && request.model.aerodynamics === 'vortex';
    // The vortex model marches for seconds: both cases as jobs, one after the other, with a progress bar.
    const [base, hhc] = vortex
      ? [await performanceJob(withHistory({...rc, hhc: []}), 'baseline'), await performanceJob(withHistory({...rc, hhc: request.hhc}), 'with HHC')]
      : await Promise.all([
        call('POST', '/v1/performance', withHistory({...rc, hhc: []})),
        call('POST', '/v1/performance', withHistory({...rc, hhc: request.hhc})),
      ]);
    // A table model: the static table's C_L over the angles the revolution reaches, for the lift loop.
    let lift = null;
    if (hhc.time_history && hhc.time_history.blade && hhc.time_history.blade.alpha_table_deg) {
      status($('status'), 'Reading the aerofoil table…', 'busy');
      lift = await staticLift(request, [base, hhc]);
    }
    status($('status'), 'Cutting the groove preview…', 'busy');
    const preview = await call('POST', '/v1/cam-previews', request);
    const checks = preview.manifest.checks || [];
    const failed = checks.filter((c) => c.passed === false);
    state.predicted = {key, request, base, hhc, preview, failed, lift};
    addPrediction(request, base, hhc);
    renderPrediction();
    status($('status'), failed.length
      ? `The cam fails ${failed.length} check${failed.length > 1 ? 's' : ''}: ${failed.map((c) => checkLabel(c.name)).join(', ')} (see the checks).`
      : 'Predicted; the checks pass. Order the cam when the figures suit you.', failed.length ? 'bad' : 'ok');
    const box = $('prediction').getBoundingClientRect();
    if (box.top > innerHeight || box.bottom < 0) $('prediction').scrollIntoView({block: 'start'});
  }, {where: $('status'), fields: $('form')});
  state.predicting = false;
  refresh();
}

// A performance request as a job (Prefer: respond-async), polled with the progress bar; its result document.
async function performanceJob(body, label) {
  const bar = $('job_progress');
  bar.max = 1;
  bar.value = 0;
  bar.hidden = false;
  try {
    const job = await call('POST', '/v1/performance', body, {headers: {Prefer: 'respond-async'}});
    for (;;) {
      const j = await call('GET', job.links.self);
      if (j.state === 'succeeded') { bar.value = 1; return j.result; }
      if (j.state === 'failed' || j.state === 'cancelled') {
        throw new Error(`the vortex-model job (${label}) ${j.state}` + (j.error ? `: ${j.error.message}` : ''));
      }
      bar.value = j.progress;
      status($('status'), `Marching the vortex wake (${label}): ${Math.round(100 * j.progress)} %`, 'busy');
      await new Promise((ok) => setTimeout(ok, 250));
    }
  } finally {
    bar.hidden = true;
  }
}

// The vortex model's time history (blade 1's effective angle Gamma / (pi c V) and the leading-edge suction
// parameter A0 against azimuth, the leading-edge shedding marked) and its flow pictures of the case with HHC.
function renderVortex(base, hhc) {
  const box = $('vortex_box');
  box.hidden = !(hhc.aerodynamics && hhc.aerodynamics.model === 'vortex');
  if (box.hidden) return;
  draw($('vortex_plot'), (host) => drawVortexHistory(host, [['baseline', 'line-base', base], ['with HHC', 'line-hhc', hhc]]));
  const a = hhc.aerodynamics, cv = hhc.convergence;
  $('vortex_note').textContent = `With HHC: ${a.revolutions} revolutions marched (last change ${expo(a.last_change, 2)} in C_T, ` +
    `${cv.periodic_converged ? 'converged' : 'not converged: the phase average is the answer'}), ${a.free_vortices} vortices at the end, ` +
    `a leading-edge vortex shed over ${pct0(a.lev_fraction)} of the revolution.`;
  const links = (hhc.flow && hhc.flow.links) || [];
  const slider = $('flow_frame');
  slider.min = '0';
  slider.step = '1';
  slider.max = String(Math.max(0, links.length - 1));
  slider.value = '0';
  slider.disabled = links.length < 2;
  state.flow = {links, azimuth: (hhc.flow && hhc.flow.azimuth_deg) || [], urls: new Map()};
  showFlowFrame(0);
}

async function showFlowFrame(k) {
  const f = state.flow;
  const img = $('flow_img');
  if (!f || !f.links.length) { img.removeAttribute('src'); $('flow_frame_at').textContent = 'no flow pictures'; return; }
  $('flow_frame_at').textContent = `${k + 1} of ${f.links.length}, blade 1 at ψ = ${fixed(f.azimuth[k], 0)}°`;
  if (!f.urls.has(k)) {
    const bytes = await fetchBytes(f.links[k]);
    f.urls.set(k, URL.createObjectURL(new Blob([bytes], {type: 'image/svg+xml'})));
  }
  if (state.flow === f) { img.src = f.urls.get(k); img.dataset.frame = String(k); }
}

function drawVortexHistory(host, series) {
  const legend = series.flatMap(([l, cls]) => [[`${l}: α_e`, cls, 'line']]).concat([['LESP (right scale: A0 ×100)', 'line-static', 'line']]);
  const c = new Chart(host, {title: 'Effective angle α_e and leading-edge suction parameter against azimuth', legend, height: 280});
  const ae = series.map(([, , r]) => r.time_history.blade.alpha_effective_deg);
  const lesp = series[series.length - 1][2].time_history.blade.lesp.map((v) => 100 * v);
  const p = c.panel().x(0, 360).y(...extent(ae.flat().concat(lesp), {withZero: true}));
  p.axisX({ticks: azimuthTicks(p), format: String});
  p.axisY('α_e (deg), 100 A0');
  const az = series[0][2].time_history.azimuth_deg;
  series.forEach(([label, cls], k) => tip(p.line(az, ae[k], cls, {'data-series': label}), `${label}: effective angle`));
  tip(p.line(az, lesp, 'line-static', {'data-series': 'lesp'}), 'with HHC: LESP A0 (×100)');
  c.xLabel('azimuth ψ (deg)');
}

function renderPrediction() {
  const {base, hhc, preview, lift} = state.predicted;
  renderVortex(base, hhc);
  $('prediction').hidden = false;
  drawSummary(base, hhc);
  draw($('bars'), (host) => drawHarmonicBars(host, [['baseline', 'bar-base', base], ['with HHC', 'bar-hhc', hhc]]));
  draw($('pitch_plot'), (host) => drawPitch(host, [['baseline', 'line-base', base], ['with HHC', 'line-hhc', hhc]]));
  $('lift_box').hidden = !lift;
  if (lift) {
    draw($('lift_plot'), (host) => drawLift(host, lift, [['baseline', 'line-base', base], ['with HHC', 'line-hhc', hhc]]));
    $('lift_note').textContent = liftNote(lift, hhc);
  }
  draw($('groove'), (host) => showGroove(host, preview.preview_svg));
  showDeparture(preview.departure_svg);
  draw($('pin_loads'), (host) => drawPinLoads(host, preview.manifest.loads));
  renderChecks(preview.manifest.checks || []);
}

// M_pin and the groove's contact force over the revolution (the manifest's loads, MODEL 11.4), one panel each on
// one azimuth axis; wall changes (backlash through the running clearance) marked. The note gives the peaks.
function drawPinLoads(host, loads) {
  const note = $('pin_loads_note');
  if (!loads) { host.textContent = ''; note.textContent = 'No pin and groove loads in this preview.'; return; }
  const a = loads.per_azimuth, pk = loads.peak;
  const panels = [['M_pin (N m)', a.m_pin_n_m, 'line-base', 'M_pin'], ['contact force (N)', a.contact_force_n, 'line-hhc', 'contact force']];
  const panelH = 130, gap = 24;
  const c = new Chart(host, {title: 'Pitch-pin moment and groove contact force against azimuth', height: 12 + 2 * panelH + gap + 40,
                             legend: panels.map(([, , cls, name]) => [name, cls, 'line']), margin: {l: 66}});
  panels.forEach(([label, ys, cls, name], k) => {
    const p = c.panel({top: c.m.t + k * (panelH + gap), height: panelH - 8}).x(0, 360).y(...extent(ys, {withZero: true}));
    p.axisY(label);
    p.axisX({ticks: azimuthTicks(p), labels: k === 1, format: String});
    tip(p.line(a.azimuth_deg, ys, cls, {'data-series': name}), name);
    for (const w of loads.wall_changes) tip(p.vline(w.azimuth_deg, 'wall-change'), `contact moves from the ${w.from} to the ${w.to} wall at ${fixed(w.azimuth_deg, 1)} deg`);
  });
  c.xLabel('azimuth ψ (deg)');
  const walls = loads.wall_changes.length ? `${loads.wall_changes.length} wall change${loads.wall_changes.length > 1 ? 's' : ''} (backlash through the clearance)` : 'no wall change';
  note.textContent = `Peak M_pin ${sig(pk.m_pin_n_m)} N m at ${fixed(pk.m_pin_azimuth_deg, 0)} deg · peak contact force ${sig(pk.contact_force_n)} N at ` +
    `${fixed(pk.contact_force_azimuth_deg, 0)} deg · contact pressure ${sig(pk.contact_pressure_mpa)} MPa (${pk.contact_pressure_wall} wall; allowable ` +
    `${sig(loads.options.allowable_contact_pressure_mpa)} MPa) · ${walls}.`;
}

function drawSummary(base, hhc) {
  const rows = [
    ['thrust (N)', base.mean.thrust_n, hhc.mean.thrust_n],
    ['power (W)', base.mean.power_w, hhc.mean.power_w],
    ['power loading (N/W)', base.mean.power_loading_n_per_w, hhc.mean.power_loading_n_per_w],
    ['peak pitch (deg)', base.pitch.peak_deg, hhc.pitch.peak_deg],
    ['vibration J = zᵀz', base.vibration.j, hhc.vibration.j],
    ['vibration V = √J', base.vibration.v, hhc.vibration.v],
  ];
  const t = $('summary');
  t.textContent = '';
  const head = t.createTHead().insertRow();
  for (const h of ['', 'baseline', 'with HHC', 'change']) headCell(head, h, {scope: 'col'});
  const body = t.createTBody();
  for (const [name, a, b] of rows) {
    const tr = body.insertRow();
    tr.dataset.quantity = name;
    headCell(tr, name, {scope: 'row'});
    for (const v of [a, b]) { const td = cell(tr, name.startsWith('vibration') ? expo(v, 3) : sig(v, 4)); td.dataset.value = String(v); }
    cell(tr, pct(a, b));
  }
}

// |C_T,n| = hypot(ctx_n, cty_n) per series [label, cls, performance document].
function drawHarmonicBars(host, series) {
  const amp = (r) => r.harmonics.ctx.map((h, i) => Math.hypot(h.amplitude, r.harmonics.cty[i].amplitude));
  const values = series.map(([, , r]) => amp(r));
  const n = Math.max(...values.map((v) => v.length));
  const c = new Chart(host, {title: 'Hub force harmonic amplitudes |C_T,n| per harmonic', legend: series.map(([l, cls]) => [l, cls]), height: 250});
  const p = c.panel().x(0, n).y(...extent(values.flat(), {withZero: true}));
  p.axisY('|C_T,n|');
  p.groupedBars(Array.from({length: n}, (_, i) => String(i + 1)),
                series.map(([name, cls], k) => ({name, cls, values: values[k]})),
                {describe: (cat, s, v) => `n = ${cat}, ${s.name}: |C_T,n| ${v.toExponential(3)}`});
  p.categories(Array.from({length: n}, (_, i) => String(i + 1)), {rotate: false});
  c.xLabel('harmonic n (per revolution)');
}

const azimuthTicks = (p) => (p.width > 420 ? [0, 45, 90, 135, 180, 225, 270, 315, 360] : [0, 90, 180, 270, 360]);

// Blade pitch against azimuth per series [label, cls, performance document with time history].
function drawPitch(host, series, {delta = false, title} = {}) {
  const ys = series.map(([, , r, b]) => (delta ? r.time_history.blade.theta_deg.map((v, i) => v - b.time_history.blade.theta_deg[i]) : r.time_history.blade.theta_deg));
  const c = new Chart(host, {title: title || 'Blade pitch against azimuth', legend: series.map(([l, cls]) => [l, cls, 'line']), height: 260});
  const p = c.panel().x(0, 360).y(...extent(ys.flat(), {withZero: delta}));
  p.axisX({ticks: azimuthTicks(p), format: String});
  p.axisY(delta ? 'Δθ (deg)' : 'pitch θ (deg)');
  series.forEach(([label, cls, r], k) => tip(p.line(r.time_history.azimuth_deg, ys[k], cls, {'data-series': label}), label));
  c.xLabel('azimuth ψ (deg)');
}

// The static C_L(alpha) of the request's aerofoil table (a stored one by name, an inline one, or the default)
// over the table angles the revolutions reach, 5 deg either side: the service's own table lookup
// (POST /v1/aerofoil-responses, quasi-steady, pitch rate 0) at one Reynolds number: rotor.aerofoil_reynolds
// when the request fixes it, else the mean of blade 1's Re over the revolution with HHC.
async function staticLift(request, docs) {
  const alphas = docs.flatMap((d) => d.time_history.blade.alpha_table_deg);
  const lo = Math.max(-180, 5 * Math.floor(Math.min(...alphas) / 5) - 5);
  const hi = Math.min(180, 5 * Math.ceil(Math.max(...alphas) / 5) + 5);
  const res = docs[docs.length - 1].time_history.blade.reynolds;
  const fixed = request.rotor && isNum(request.rotor.aerofoil_reynolds);
  const reynolds = fixed ? request.rotor.aerofoil_reynolds : res.reduce((a, b) => a + b, 0) / res.length;
  const n = Math.round((hi - lo) / LIFT_STEP_DEG) + 1;
  const alpha = Array.from({length: n}, (_, i) => lo + i * LIFT_STEP_DEG);
  const body = {aerodynamics: 'quasi_steady_table', reynolds,
                time_series: {time_s: alpha.map((_, i) => i), alpha_deg: alpha, speed_m_s: alpha.map(() => 1), pitch_rate_deg_s: alpha.map(() => 0)}};
  if (request.rotor && request.rotor.aerofoil !== undefined) body.aerofoil = request.rotor.aerofoil;
  const r = await call('POST', '/v1/aerofoil-responses', body);
  return {alpha: r.series.alpha_deg, cl: r.series.cl, reynolds, fixed, aerofoil: r.aerofoil,
          reMin: Math.min(...res), reMax: Math.max(...res)};
}

// C_L of blade 1 against the angle the table is read at, over the revolution (the loop closed), per series
// [label, cls, performance document], on the static table's curve.
function drawLift(host, lift, series) {
  const legend = [[`static table (${lift.aerofoil}, Re ${sig(lift.reynolds, 3)})`, 'line-static', 'line'], ...series.map(([l, cls]) => [l, cls, 'line'])];
  const c = new Chart(host, {title: 'Lift coefficient against the table angle over the revolution, on the static table', legend, height: 300});
  const ys = series.flatMap(([, , r]) => r.time_history.blade.cl).concat(lift.cl);
  const p = c.panel().x(lift.alpha[0], lift.alpha[lift.alpha.length - 1]).y(...extent(ys, {withZero: true}));
  p.axisX();
  p.axisY('C_L');
  tip(p.line(lift.alpha, lift.cl, 'line-static', {'data-series': 'static', 'data-points': lift.alpha.length}), legend[0][0]);
  const closed = (a) => a.concat(a.slice(0, 1));
  for (const [label, cls, r] of series) {
    const b = r.time_history.blade;
    tip(p.line(closed(b.alpha_table_deg), closed(b.cl), cls, {'data-series': label, 'data-points': b.cl.length}), `${label}: one revolution`);
  }
  c.xLabel('angle the table is read at α (deg)');
}

function liftNote(lift, hhc) {
  const re = lift.fixed ? `at rotor.aerofoil_reynolds, Re ${sig(lift.reynolds, 3)}`
    : `at Re ${sig(lift.reynolds, 3)}, the mean over the revolution (blade 1's Re runs from ${sig(lift.reMin, 3)} to ${sig(lift.reMax, 3)})`;
  const st = hhc.stall;
  const stall = st && isNum(st.separated_fraction) ? ` With HHC the flow is separated (f < ${st.separated_below_f}) over ${pct0(st.separated_fraction)} of the revolution; peak |α| ${fixed(st.peak_alpha_deg, 1)}° at ${fixed(st.peak_alpha_azimuth_deg, 0)}°.` : '';
  return `The static curve is the table ${re}.${stall}`;
}
const pct0 = (f) => `${(100 * f).toFixed(0)} %`;

// The service's plan view with its text moved into the legend under it (a drawing in mm shrinks its text
// to a few pixels on a phone), and a scale bar.
function showGroove(host, text) {
  host.textContent = '';
  const doc = new DOMParser().parseFromString(text, 'image/svg+xml');
  const root = doc.documentElement;
  if (root.nodeName.toLowerCase() !== 'svg') { host.textContent = 'no preview'; return; }
  root.querySelectorAll('script, foreignObject').forEach((s) => s.remove());
  const legend = $('groove_legend');
  legend.textContent = '';
  const texts = [...root.querySelectorAll('text')];
  for (const t of texts) {
    const s = t.textContent.trim();
    if (s) legend.appendChild(el('li', {}, el('span', {class: 'swatch', style: `background:${t.getAttribute('fill') || '#333'}`}), s));
    t.remove();
  }
  root.removeAttribute('width');
  root.removeAttribute('height');
  const svg = document.importNode(root, true);
  svg.setAttribute('role', 'img');
  svg.setAttribute('aria-label', 'groove preview, plan view in mm');
  host.appendChild(svg);
  const vb = (svg.getAttribute('viewBox') || '').split(/\s+/).map(Number);
  if (vb.length !== 4) return;
  const [x0, y0, w, h] = vb;
  const px = host.clientWidth ? Math.min(host.clientWidth, svg.getBoundingClientRect().width || host.clientWidth) / w : 4;
  const raw = w / 4, mag = 10 ** Math.floor(Math.log10(raw));
  const len = [1, 2, 2.5, 5, 10].map((m) => m * mag).filter((v) => v <= raw).pop() || mag;
  const fs = 12 / px;
  const bx = x0 + 0.04 * w, by = y0 + h - 0.05 * h;
  const g = svgEl('g', {class: 'scale-bar', 'data-mm': len}, svg);
  svgEl('rect', {x: bx, y: by - 0.012 * h, width: len, height: 0.012 * h, fill: '#222'}, g);
  svgEl('text', {x: bx + len + fs * 0.5, y: by, 'font-size': fs.toFixed(3), 'font-family': 'sans-serif', fill: '#222'}, g).textContent = `${len} mm`;
  legend.appendChild(el('li', {}, el('span', {class: 'swatch bar'}), `scale bar: ${len} mm`));
}

function showDeparture(text) {
  const host = $('departure');
  host.textContent = '';
  const doc = new DOMParser().parseFromString(text, 'image/svg+xml');
  if (doc.documentElement.nodeName.toLowerCase() !== 'svg') return;
  doc.documentElement.querySelectorAll('script, foreignObject').forEach((s) => s.remove());
  doc.documentElement.removeAttribute('height');
  doc.documentElement.setAttribute('width', '100%');
  host.appendChild(document.importNode(doc.documentElement, true));
}

// ---------- checks ----------

const CHECK_LABEL = {
  centreline_closed: 'Groove centreline closes on itself', centreline_simple: 'Centreline does not cross itself',
  radius_of_curvature: 'Radius of curvature (no undercut)', groove_walls_simple: 'Groove walls do not cross',
  wall_outer_edge: 'Wall from the groove to the plate edge', wall_bore: 'Wall from the groove to the bore',
  wall_bolt_holes: 'Wall around the bolt holes', wall_notch: 'Wall from the groove to the index notch',
  floor_thickness: 'Floor under the groove', pressure_angle: 'Pressure angle on the pin', pin_load_factor: 'Pin load factor',
  peak_pitch: 'Peak pitch', pitch_rate: 'Pitch rate per degree of azimuth', pitch_rate_at_rpm: 'Pitch rate at this speed',
  solid_valid: 'Printable solid (closed, 2-manifold, no self-intersection)',
};
const checkLabel = (name) => CHECK_LABEL[name] || name.replace(/_/g, ' ');

const SEVERITY = {ok: ['✓', 'passes'], warning: ['⚠', 'warning'], error: ['✗', 'fails'], info: ['ℹ', 'figure']};

function unitText(u) { return u === '1' ? '' : u === 'bool' ? '' : ' ' + u; }

// "≥ 10.3 mm" for a minimum, "≤ 65 deg" for a maximum (from margin = value − limit or limit − value).
function limitText(c) {
  if (!isNum(c.limit)) return '—';
  if (c.unit === 'bool') return c.limit ? 'must hold' : '—';
  const asMin = isNum(c.value) && isNum(c.margin) && Math.abs(c.value - c.limit - c.margin) <= 1e-9 * Math.max(1, Math.abs(c.limit));
  const asMax = isNum(c.value) && isNum(c.margin) && Math.abs(c.limit - c.value - c.margin) <= 1e-9 * Math.max(1, Math.abs(c.limit));
  const sign = asMin && !asMax ? '≥ ' : asMax ? '≤ ' : '';
  return sign + sig(c.limit, 4) + unitText(c.unit);
}

function valueText(c) {
  if (c.unit === 'bool') return c.value ? 'yes' : 'no';
  return isNum(c.value) ? sig(c.value, 4) + unitText(c.unit) : '—';
}

function renderChecks(checks) {
  const t = $('checks');
  t.textContent = '';
  const head = t.createTHead().insertRow();
  for (const h of ['', 'check', 'value', 'limit', 'margin', 'where; what to change']) headCell(head, h, {scope: 'col'});
  const body = t.createTBody();
  const count = {ok: 0, warning: 0, error: 0, info: 0};
  for (const c of checks) {
    const sev = c.passed === false ? 'error' : SEVERITY[c.severity] ? c.severity : 'ok';
    ++count[sev];
    const tr = body.insertRow();
    tr.className = sev;
    tr.dataset.check = c.name;
    tr.dataset.severity = sev;
    const [icon, word] = SEVERITY[sev];
    const st = cell(tr, '', 'state');
    st.append(el('span', {'aria-hidden': 'true', text: icon}), el('span', {class: 'word', text: ' ' + word}));
    const name = cell(tr, '', 'name');
    name.append(checkLabel(c.name), el('code', {text: c.name}));
    name.dataset.value = `${checkLabel(c.name)} (${c.name})`;
    cell(tr, valueText(c), 'value').dataset.value = c.value ?? '';
    cell(tr, limitText(c), 'limit').dataset.value = c.limit ?? '';
    cell(tr, c.unit === 'bool' ? '—' : isNum(c.margin) ? sig(c.margin, 3) + unitText(c.unit) : '—', 'margin').dataset.value = c.margin ?? '';
    const where = cell(tr, c.where || '', 'where');
    if (c.advice) where.append(el('span', {class: 'advice', text: (c.where ? ' — ' : '') + c.advice}));
    for (const [td, label] of [[st, 'state'], [name, 'check'], [tr.cells[2], 'value'], [tr.cells[3], 'limit'], [tr.cells[4], 'margin'], [where, 'where']]) td.dataset.label = label;
  }
  $('checks_summary').textContent = `${count.ok} pass, ${count.warning} warning${count.warning === 1 ? '' : 's'}, ${count.error} fail` +
    (count.info ? `; ${count.info} figure${count.info === 1 ? '' : 's'} without a limit` : '') + '.';
  $('checks_summary').className = count.error ? 'bad' : count.warning ? 'warn' : 'ok';
}

// ---------- optimisation ----------

const OPT_METHODS = [['single_step', 'single step (HHC loop, pseudo-inverse)'], ['ipopt', 'interior point (Ipopt)'], ['nlopt', 'NLopt (SLSQP)']];
const OPT_FIELDS = [['opt_max_amplitude', 'max_amplitude_deg'], ['opt_wz', 'output_weights'], ['opt_wu', 'input_weight_per_deg2']];
const OPT_CONSTRAINTS = [['opt_min_thrust', 'min_thrust_ratio'], ['opt_min_pl', 'min_power_loading_ratio'], ['opt_max_pitch', 'max_abs_pitch_deg']];

function optimisationRequest(mark) {
  const {ok: caseOk, request} = buildRequest({mark});
  let ok = caseOk;
  const opt = {method: $('opt_method').value};
  const hs = readList($('opt_harmonics'), {what: 'harmonic'});
  if (mark) setError($('opt_harmonics'), hs.error || '');
  if (hs.error) ok = false; else opt.harmonics = hs.value;
  for (const [id, member] of OPT_FIELDS) {
    const r = readNumber($(id));
    if (mark) setError($(id), r.error || '');
    if (r.error) ok = false; else if (r.value !== undefined) opt[member] = r.value;
  }
  const cons = {};
  for (const [id, member] of OPT_CONSTRAINTS) {
    const r = readNumber($(id));
    if (mark) setError($(id), r.error || '');
    if (r.error) ok = false; else if (r.value !== undefined) cons[member] = r.value;
  }
  if (Object.keys(cons).length) opt.constraints = cons;
  // The optimum is found from the eccentric schedule alone; its inputs replace the table's.
  return {ok, request: {...caseOf(request), optimisation: opt}};
}

async function optimise() {
  clearErrors($('form'));
  const {ok, request} = optimisationRequest(true);
  if (!ok) { fieldsProblem($('optimise_status')); return; }
  state.predicting = true;
  refresh();
  const result = await act(() => call('POST', '/v1/optimisations', request),
                           {where: $('optimise_status'), fields: $('form'), buttons: [$('optimise')], busyText: 'Optimising the HHC inputs…'});
  state.predicting = false;
  if (!result) { refresh(); return; }
  await setHhcRows(result.inputs.map((h) => ({harmonic: h.harmonic, amplitude_deg: h.amplitude_deg, phase_deg: h.phase_deg})));
  renderOptimisation(result, request);
  status($('optimise_status'), `${result.status.replace(/_/g, ' ')}: ${result.message}. The inputs found are in the table; predicting…`,
         result.status === 'converged' ? 'ok' : 'bad');
  refresh();
  await predict();
}

const STATUS_CLASS = {converged: 'ok', iteration_limit: 'warn', infeasible: 'bad', failed: 'bad'};

function constraintLabel(name) {
  const m = /^amplitude_(\d+)$/.exec(name);
  if (m) return `amplitude of the ${m[1]}/Rev input (deg)`;
  return {min_thrust_ratio: 'thrust / baseline thrust', min_power_loading_ratio: 'power loading / baseline power loading',
          max_abs_pitch: 'peak |pitch| (deg)'}[name] || name.replace(/_/g, ' ');
}

function renderOptimisation(r, request) {
  $('optimisation').hidden = false;
  const badge = $('opt_badge');
  badge.textContent = r.status.replace(/_/g, ' ');
  badge.className = 'badge ' + (STATUS_CLASS[r.status] || 'warn');
  $('opt_message').textContent = `${OPT_METHODS.find(([m]) => m === r.method)?.[1] || r.method}${r.nlopt_algorithm ? ' ' + r.nlopt_algorithm : ''}: ${r.message}.`;

  const t = $('opt_table');
  t.textContent = '';
  const head = t.createTHead().insertRow();
  for (const h of ['', 'J', 'V', 'reduction of J', 'reduction of V']) headCell(head, h, {scope: 'col'});
  const body = t.createTBody();
  const row = (name, j, v, rj, rv, key) => {
    const tr = body.insertRow();
    tr.dataset.row = key;
    headCell(tr, name, {scope: 'row'});
    cell(tr, expo(j)).dataset.value = j;
    cell(tr, expo(v)).dataset.value = v;
    cell(tr, rj === null ? '—' : fixed(rj.percent, 1) + ' %');
    cell(tr, rv === null ? '—' : fixed(rv.percent, 1) + ' %');
  };
  row('baseline (no HHC)', r.objective.baseline_j, r.objective.baseline_v, null, null, 'baseline');
  row('with the inputs found (model re-run)', r.objective.optimised_j, r.objective.optimised_v, r.reduction.j, r.reduction.v, 'optimised');
  if (r.linear_prediction) {
    const lp = r.linear_prediction;
    row('linear prediction z_bl + T u', lp.j, lp.v, lp.reduction.j, lp.reduction.v, 'linear');
  }
  const foot = t.createTFoot().insertRow();
  foot.insertCell().textContent = 'ratios to the baseline';
  const fc = foot.insertCell();
  fc.colSpan = 4;
  fc.textContent = `thrust ${sig(r.ratios.thrust)}, power ${sig(r.ratios.power)}, power loading ${sig(r.ratios.power_loading)}; input penalty uᵀWu u ${sig(r.objective.input_penalty)}`;

  const it = $('opt_inputs');
  it.textContent = '';
  const ih = it.createTHead().insertRow();
  for (const h of ['harmonic', 'amplitude (deg)', 'phase (deg)', 'sine (deg)', 'cosine (deg)']) headCell(ih, h, {scope: 'col'});
  const ib = it.createTBody();
  for (const h of r.inputs) {
    const tr = ib.insertRow();
    cell(tr, `${h.harmonic}/Rev`);
    for (const v of [h.amplitude_deg, h.phase_deg, h.sine_deg, h.cosine_deg]) cell(tr, fixed(v, 3)).dataset.value = v;
  }

  const ct = $('opt_constraints');
  ct.textContent = '';
  const chh = ct.createTHead().insertRow();
  for (const h of ['', 'constraint', 'value', 'limit']) headCell(chh, h, {scope: 'col'});
  const cb = ct.createTBody();
  for (const c of r.constraints) {
    const tr = cb.insertRow();
    tr.className = c.satisfied ? 'ok' : 'error';
    tr.dataset.constraint = c.name;
    cell(tr, c.satisfied ? '✓ holds' : '✗ violated', 'state');
    cell(tr, constraintLabel(c.name));
    cell(tr, sig(c.value)).dataset.value = c.value;
    cell(tr, (c.kind === 'min' ? '≥ ' : '≤ ') + sig(c.limit)).dataset.value = c.limit;
  }
  if (!r.constraints.length) cb.insertRow().insertCell().textContent = 'none';

  const wt = $('opt_weights');
  wt.textContent = '';
  const wb = wt.createTBody();
  const o = request.optimisation;
  const describeMember = (member) => {
    const s = state.contract && schemaAt(state.contract, 'OptimisationRequest', '/optimisation/' + member);
    return s && s.description ? s.description.trim() : '';
  };
  const given = (member, text) => (o[member] !== undefined ? text(o[member]) : `not given: ${describeMember(member) || 'the default'}`);
  const wrow = (name, text) => { const tr = wb.insertRow(); headCell(tr, name, {scope: 'row'}); cell(tr, text); };
  wrow('output weights Wz', given('output_weights', (v) => `${sig(v)} on every z entry`));
  wrow('input weight Wu', given('input_weight_per_deg2', (v) => `${sig(v)} per deg² on every input`));
  wrow('reference z', given('reference_z', () => 'given'));
  wrow('largest amplitude', given('max_amplitude_deg', (v) => `${sig(v)} deg per harmonic`));
  wrow('harmonics', (o.harmonics || []).map((n) => `${n}/Rev`).join(', '));
  const st = r.statistics;
  wrow('work', `${st.model_evaluations} model evaluations, ${st.derivative_evaluations} derivative passes, ${st.iterations ?? '—'} iterations, ${fixed(st.wall_time_s, 2)} s`);
}

// ---------- order ----------

async function order() {
  clearErrors($('form'));
  const {ok, request} = buildRequest({mark: true});
  if (!ok) { fieldsProblem($('status')); return; }
  const key = JSON.stringify(request);
  if (!state.predicted || state.predicted.key !== key) { status($('status'), 'Predict first: the inputs changed since the prediction.'); refresh(); return; }
  // The label and notes are the stored cam's metadata, not part of the inputs the prediction was for.
  const body = structuredClone(request);
  if ($('cam_label').value !== '') body.label = $('cam_label').value;
  if ($('cam_notes').value !== '') body.notes = $('cam_notes').value;
  const cam = await act(() => call('POST', '/v1/cams', body),
                        {where: $('status'), fields: $('form'), buttons: [$('order'), $('predict')], busyText: 'Generating and storing the cam…', after: refresh,
                         onProblem: (p) => { if (p.report && Array.isArray(p.report.checks)) renderChecks(p.report.checks); }});
  if (!cam) return;
  state.ordered = {key, cam};
  state.lastCam = cam;
  state.cams.set(cam.id, cam);
  status($('status'), `Cam ${cam.id} ordered: its files are in Your cam.`, 'ok');
  refresh();
  $('ordered').scrollIntoView({block: 'start'});
  $('ordered_head').focus({preventScroll: true});
  showPart(cam, 'the cam of the inputs in the form');
  await loadCams(true);
}

// ---------- past cams ----------

function hhcSummary(list) {
  const hs = (list || []).filter((h) => h.amplitude_deg > 1e-9);
  return hs.length ? hs.map((h) => `${h.harmonic}/Rev ${fixed(h.amplitude_deg, 2)}° at ${fixed(h.phase_deg, 1)}°`).join('; ') : 'none';
}

async function loadCams(reset) {
  await act(async () => {
    const url = '/v1/cams?limit=10' + (!reset && state.nextCursor ? '&cursor=' + encodeURIComponent(state.nextCursor) : '');
    const page = await call('GET', url);
    const body = $('cam_list').tBodies[0];
    if (reset) body.textContent = '';
    for (const c of page.items) { state.cams.set(c.id, c); body.appendChild(camRow(c)); }
    state.nextCursor = page.next_cursor;
    $('more').hidden = !state.nextCursor;
    status($('cams_status'), body.rows.length ? '' : 'No cams stored yet.', 'ok');
  }, {where: $('cams_status'), buttons: [$('more')]});
  renderCompareButton();
}

function camRow(c) {
  const m = c.manifest || {};
  const tr = el('tr', {dataset: {id: c.id}});
  const pick = el('input', {type: 'checkbox', 'aria-label': `compare cam ${c.id}`, class: 'pick'});
  pick.checked = state.picked.has('c:' + c.id);
  pick.addEventListener('change', () => { togglePick('c:' + c.id, pick.checked); });
  tr.appendChild(el('td', {dataset: {label: 'compare'}}, pick));
  tr.appendChild(el('td', {dataset: {label: 'ordered'}, text: shortTime(c.created_at), title: c.created_at}));
  tr.appendChild(labelCell(c));
  const rpm = m.inputs && m.inputs.resolved ? m.inputs.resolved.rpm : undefined;
  tr.appendChild(el('td', {dataset: {label: 'speed, pitch'}, text: `${isNum(rpm) ? sig(rpm) + ' RPM' : '—'}, ${m.pitch ? fixed(m.pitch.amplitude_deg, 1) + '°' : '—'}`}));
  tr.appendChild(el('td', {dataset: {label: 'HHC inputs'}, text: hhcSummary(m.pitch && m.pitch.hhc)}));
  const j = m.performance && m.performance.vibration ? m.performance.vibration.j : undefined;
  tr.appendChild(el('td', {dataset: {label: 'vibration J', value: j ?? ''}, text: expo(j)}));
  const warn = (m.checks || []).filter((x) => x.severity === 'warning').length;
  tr.appendChild(el('td', {dataset: {label: 'checks'}, text: m.passed ? (warn ? `pass, ${warn} warning${warn > 1 ? 's' : ''}` : 'pass') : `draft: fails ${(m.failed || []).join(', ')}`}));
  const files = el('td', {dataset: {label: 'cam'}, class: 'files'});
  files.append(el('code', {class: 'id', text: c.id}), el('br'));
  const reopen = el('button', {type: 'button', class: 'small reopen', text: 'Reopen', title: 'put this cam\'s inputs in the form', 'aria-label': `reopen the inputs of cam ${c.id} in the form`});
  reopen.addEventListener('click', () => reopenCam(c));
  const view = el('button', {type: 'button', class: 'small view3d', text: '3D', 'aria-label': `3D view of cam ${c.id}`});
  view.addEventListener('click', () => showPart(c, `cam ${c.id}, ordered ${shortTime(c.created_at)}`, true));
  files.append(reopen, ' ', view, ' ');
  const files3 = [['STL', c.links.stl, true], ['3MF', c.links['3mf'], true], ['DXF', c.links.dxf, true], ['preview', c.links.preview, false], ['departure', c.links.departure, false]];
  for (const [label, href, dl] of files3.filter(([, href]) => href)) {
    files.append(link(href, label, {download: dl, blank: !dl, label: `${label} of cam ${c.id}`}), ' ');
  }
  tr.appendChild(files);
  return tr;
}

// The cam's label (its notes as a paragraph under it) and an editor for both: PATCH /v1/cams/{id} changes only them.
function labelCell(c) {
  const td = el('td', {dataset: {label: 'label'}, class: 'cam-label'});
  const show = () => {
    td.textContent = '';
    td.append(el('span', {class: 'label-text', text: c.label || '—'}));
    if (c.notes) td.append(el('p', {class: 'unit notes-text', text: c.notes}));
    const edit = el('button', {type: 'button', class: 'small edit-label', text: 'Edit', 'aria-label': `edit the label and notes of cam ${c.id}`});
    edit.addEventListener('click', editor);
    td.append(' ', edit);
  };
  const editor = () => {
    td.textContent = '';
    const box = el('div', {class: 'label-edit'});
    const lab = el('input', {type: 'text', 'aria-label': `label of cam ${c.id}`, dataset: {pointer: '/label', kind: 'text'}, class: 'edit-label-input'});
    lab.value = c.label || '';
    const notes = el('textarea', {rows: 3, 'aria-label': `notes of cam ${c.id}`, dataset: {pointer: '/notes'}, class: 'edit-notes-input'});
    notes.value = c.notes || '';
    const save = el('button', {type: 'button', class: 'small save-label', text: 'Save'});
    const cancel = el('button', {type: 'button', class: 'small', text: 'Cancel'});
    const st = el('p', {class: 'status', role: 'status', hidden: true});
    const buttons = el('div', {}, save, ' ', cancel);
    box.append(lab, notes, buttons, st);
    td.append(box);
    lab.focus();
    cancel.addEventListener('click', show);
    save.addEventListener('click', async () => {
      clearErrors(box);
      const cam = await act(() => call('PATCH', `/v1/cams/${c.id}`, {label: lab.value, notes: notes.value}),
                            {where: st, fields: box, buttons: [save, cancel], busyText: 'Saving…'});
      if (!cam) return;
      c = cam;
      state.cams.set(cam.id, cam);
      if (state.lastCam && state.lastCam.id === cam.id) state.lastCam = cam;
      show();
      td.querySelector('.edit-label').focus();
    });
  };
  show();
  return td;
}

// Form fields filled from a cam's request (and its label and notes); what the form cannot show is kept (and said) so the request stays
// the stored one. The HHC inputs are the schedule that was cut (an optimisation's inputs included).
async function reopenCam(c) {
  const m = c.manifest;
  const req = structuredClone((m.inputs && m.inputs.request) || {});
  const take = (obj, path) => {
    let at = obj;
    for (const k of path.slice(0, -1)) { if (!at || typeof at !== 'object') return undefined; at = at[k]; }
    if (!at || typeof at !== 'object') return undefined;
    const v = at[path[path.length - 1]];
    delete at[path[path.length - 1]];
    return v;
  };
  const paths = {rpm: ['operating_point', 'rpm'], amplitude_deg: ['operating_point', 'pitch', 'amplitude_deg'],
                 phase_deg: ['operating_point', 'pitch', 'phase_deg'], radius_m: ['rotor', 'radius_m'], span_m: ['rotor', 'span_m'],
                 chord_m: ['rotor', 'chord_m'], blade_count: ['rotor', 'blade_count'], air_pressure_pa: ['air', 'pressure_pa'],
                 air_temperature_k: ['air', 'temperature_k'], bearing_od_mm: ['cam', 'bearing_od_mm'],
                 clearance_mm: ['cam', 'clearance_mm'], groove_depth_mm: ['cam', 'groove_depth_mm'],
                 plate_thickness_mm: ['cam', 'plate_thickness_mm'], bolt_count: ['cam', 'bolts', 'count']};
  for (const [id, path] of Object.entries(paths)) {
    const v = take(req, path);
    $(id).value = v === undefined ? '' : String(v);
  }
  reopenAerodynamics(req, take);
  // Its label and notes too (as last saved: an edit under Past cams updates state.cams), to order a variant
  // under the same name or edit it first.
  const stored = state.cams.get(c.id) || c;
  $('cam_label').value = stored.label || '';
  $('cam_notes').value = stored.notes || '';
  const fromOptimisation = req.optimisation !== undefined;
  delete req.hhc;
  delete req.optimisation;
  if (req.cam) delete req.cam.draft;
  const prune = (o) => {
    for (const [k, v] of Object.entries(o)) if (v && typeof v === 'object' && !Array.isArray(v)) { prune(v); if (!Object.keys(v).length) delete o[k]; }
    return o;
  };
  prune(req);
  state.extras = Object.keys(req).length ? req : null;
  await setHhcRows((m.pitch && m.pitch.hhc ? m.pitch.hhc : []).filter((h) => h.amplitude_deg > 0)
    .map((h) => ({harmonic: h.harmonic, amplitude_deg: h.amplitude_deg, phase_deg: h.phase_deg})));
  document.querySelector('input[name=hhc_mode][value=typed]').checked = true;
  $('optimise_box').hidden = true;
  showExtras(fromOptimisation);
  clearErrors($('form'));
  const {ok, request} = buildRequest({mark: true});
  state.ordered = ok ? {key: JSON.stringify(request), cam: c, reopened: true} : null;
  status($('status'), `The inputs of cam ${c.id} are in the form` + (fromOptimisation ? ' (its HHC inputs came from an optimisation and are typed in now)' : '') + '. Predict to see its figures.', 'ok');
  refresh();
  $('form').scrollIntoView({block: 'start'});
  $('rpm').focus({preventScroll: true});
}

// The aerodynamics fields from a cam's request; what they cannot show (another model, an inline table) stays
// in the request's extras.
function reopenAerodynamics(req, take) {
  const m = req.model || {};
  const model = m.aerodynamics === undefined || m.aerodynamics === 'indicial' ? 'attached' : m.aerodynamics;
  const offered = [...$('aero_model').options].some((o) => o.value === model);
  $('aero_model').value = offered ? model : 'attached';
  if (offered) delete m.aerodynamics;
  const foil = req.rotor && req.rotor.aerofoil;
  $('aerofoil').value = '';
  if (typeof foil === 'string') {
    if (![...$('aerofoil').options].some((o) => o.value === foil)) $('aerofoil').appendChild(el('option', {value: foil, text: foil}));
    $('aerofoil').value = take(req, ['rotor', 'aerofoil']);
  }
  const ds = m.dynamic_stall || {};
  for (const [sel, member, choices] of [['ds_formulation', 'formulation', DS_FORMULATIONS], ['ds_f_st', 'f_st', DS_FST]]) {
    const v = ds[member];
    if (v === undefined) $(sel).value = $(sel).dataset.default || choices[0][0];
    else if ([...$(sel).options].some((o) => o.value === v)) { $(sel).value = v; delete ds[member]; }
  }
  for (const [id, member] of DS_FIELDS) {
    const v = take(req, ['model', 'dynamic_stall', member]);
    $(id).value = v === undefined ? '' : String(v);
  }
  showAeroFields();
}

function showAeroFields() {
  const aero = $('aero_model').value;
  for (const e of document.querySelectorAll('#aero_box .table-only')) e.hidden = aero === 'attached' || aero === 'vortex';
  for (const e of document.querySelectorAll('#aero_box .ds-only')) e.hidden = aero !== 'dynamic_stall';
  for (const e of document.querySelectorAll('#aero_box .vortex-only')) e.hidden = aero !== 'vortex';
}

// The choices of a select: those of `choices` the contract's enum at `pointer` has, its default chosen.
function fillChoices(sel, choices, pointer) {
  const s = state.contract ? schemaAt(state.contract, 'CamRequest', pointer) : null;
  const kept = sel.value;
  sel.textContent = '';
  for (const [v, label] of choices) if (!s || !s.enum || s.enum.includes(v)) sel.appendChild(el('option', {value: v, text: label}));
  const def = s && s.default !== undefined && [...sel.options].some((o) => o.value === s.default) ? s.default : sel.options[0].value;
  sel.dataset.default = def;
  sel.value = [...sel.options].some((o) => o.value === kept) && kept ? kept : def;
}

// The stored aerofoils' names (GET /v1/aerofoils, newest first), after the default table.
async function loadAerofoils() {
  const sel = $('aerofoil');
  const kept = sel.value;
  try {
    const names = [];
    let url = '/v1/aerofoils?limit=100';
    for (let page = 0; url && page < 10; ++page) {
      const doc = await call('GET', url);
      names.push(...doc.items.map((a) => a.name));
      url = doc.next;
    }
    for (const o of [...sel.options]) if (o.value) o.remove();
    for (const n of names) sel.appendChild(el('option', {value: n, text: n}));
    if (kept && !names.includes(kept)) sel.appendChild(el('option', {value: kept, text: kept}));
    sel.value = kept;
    $('aerofoils_status').hidden = true;
  } catch (e) {
    $('aerofoils_status').hidden = false;
    $('aerofoils_status').textContent = `The stored aerofoils did not load (${e.problem ? problemText(e.problem) : e.message}); the default table is offered.`;
  }
}

function flatMembers(o, prefix = '') {
  return Object.entries(o).flatMap(([k, v]) => (v && typeof v === 'object' && !Array.isArray(v) ? flatMembers(v, prefix + k + '.') : [`${prefix}${k} = ${JSON.stringify(v)}`]));
}

function showExtras() {
  const box = $('extras');
  box.hidden = !state.extras;
  if (state.extras) $('extras_text').textContent = `Also in this cam's request, with no field here (kept in the requests): ${flatMembers(state.extras).join(', ')}.`;
}

// ---------- 3D view ----------

async function showPart(cam, note, scroll = false) {
  $('part').hidden = false;
  $('part_for').textContent = note ? `· ${note}` : '';
  $('part').dataset.cam = cam.id;
  if (!state.part) {
    const renderer = new URLSearchParams(location.search).get('renderer') || 'auto';
    state.part = new PartView($('part_canvas'), {renderer});
  }
  if (scroll) $('part').scrollIntoView({block: 'start'});
  $('part_info').textContent = 'Loading the STL…';
  delete $('part_info').dataset.triangles;
  state.partCam = cam.id;
  try {
    const bytes = await fetchBytes(cam.links.stl);
    if (state.partCam !== cam.id) return;
    const stl = parseStl(bytes);
    state.part.show(stl);
    const size = [0, 1, 2].map((a) => fixed(stl.max[a] - stl.min[a], 1));
    const info = $('part_info');
    info.dataset.triangles = String(stl.triangles);
    info.textContent = `${stl.triangles} triangles · ${size.join(' × ')} mm · volume ${volume(stl).toFixed(0)} mm³ · drawn with ${state.part.renderer === 'webgl' ? 'WebGL' : 'the 2D canvas'}`;
    $('part_canvas').setAttribute('aria-label', `3D view of cam ${cam.id}: ${stl.triangles} triangles, ${size.join(' by ')} mm`);
  } catch (e) {
    $('part_info').textContent = `The STL could not be shown: ${e.problem ? problemText(e.problem) : e.message}`;
  }
}

// ---------- compare ----------

function addPrediction(request, base, hhc) {
  const n = state.predictions.length + 1;
  const op = request.operating_point;
  const label = `prediction ${n}: ${sig(op.rpm)} RPM, ${sig(op.pitch.amplitude_deg)}°, HHC ${hhcSummary(hhc.pitch.hhc)}`;
  const p = {id: n, label, request, base, hhc};
  state.predictions.push(p);
  const pick = el('input', {type: 'checkbox', class: 'pick', 'aria-label': `compare ${label}`});
  pick.addEventListener('change', () => togglePick('p:' + n, pick.checked));
  const li = el('li', {dataset: {prediction: n}}, el('label', {class: 'inline'}, pick, ' ' + label));
  $('predictions').appendChild(li);
  $('predictions_box').hidden = false;
}

function togglePick(key, on) {
  if (on) state.picked.add(key); else state.picked.delete(key);
  renderCompareButton();
}

function renderCompareButton() {
  const n = state.picked.size;
  $('compare_go').disabled = n < 2;
  $('compare_go').textContent = n >= 2 ? `Compare ${n}` : 'Compare';
  $('compare_why').textContent = n >= 2 ? `${n} ticked` : `tick at least two (${n} ticked)`;
}

const SERIES = ['s0', 's1', 's2', 's3', 's4', 's5', 's6', 's7'];

async function compare() {
  const picks = [...state.picked];
  const items = await act(async () => Promise.all(picks.map(async (key) => {
    if (key.startsWith('p:')) {
      const p = state.predictions[Number(key.slice(2)) - 1];
      return {key, label: p.label, short: `prediction ${p.id}`, base: p.base, hhc: p.hhc};
    }
    const c = state.cams.get(key.slice(2));
    const m = c.manifest;
    const rc = caseOf(structuredClone(m.inputs.request || {}));
    delete rc.optimisation;
    const inputs = (m.pitch.hhc || []).map((h) => ({harmonic: h.harmonic, sine_deg: h.sine_deg, cosine_deg: h.cosine_deg}));
    const model = {...(rc.model || {}), time_history: true};
    const [base, hhc] = await Promise.all([call('POST', '/v1/performance', {...rc, model, hhc: []}),
                                           call('POST', '/v1/performance', {...rc, model, hhc: inputs})]);
    return {key, label: `cam ${c.id} (${shortTime(c.created_at)}): HHC ${hhcSummary(m.pitch.hhc)}`, short: `cam …${c.id.slice(-6)}`, base, hhc};
  })), {where: $('compare_status'), buttons: [$('compare_go')], busyText: 'Evaluating the schedules…', after: renderCompareButton});
  if (!items) return;
  status($('compare_status'), '');
  $('compare_result').hidden = false;
  $('compare_result').dataset.count = String(items.length);
  const series = items.map((it, k) => [it.short, SERIES[k % SERIES.length], it.hhc, it.base]);
  draw($('cmp_pitch'), (host) => drawPitch(host, series, {title: 'Blade pitch against azimuth, compared'}));
  draw($('cmp_dtheta'), (host) => drawPitch(host, series, {delta: true, title: 'HHC part of the pitch schedule against azimuth, compared'}));
  draw($('cmp_harmonics'), (host) => drawHarmonicBars(host, series.map(([l, cls, r]) => [l, cls, r])));
  const t = $('cmp_table');
  t.textContent = '';
  const head = t.createTHead().insertRow();
  for (const h of ['', 'item', 'speed (RPM)', 'pitch amplitude (deg)', 'HHC inputs', 'thrust (N)', 'power (W)', 'J', 'V', 'J vs no HHC']) headCell(head, h, {scope: 'col'});
  const body = t.createTBody();
  items.forEach((it, k) => {
    const tr = body.insertRow();
    tr.dataset.key = it.key;
    cell(tr, '').appendChild(el('span', {class: 'swatch ' + SERIES[k % SERIES.length]}));
    cell(tr, it.label);
    cell(tr, sig(it.hhc.operating_point.rpm)).dataset.value = it.hhc.operating_point.rpm;
    cell(tr, sig(it.hhc.pitch.amplitude_deg)).dataset.value = it.hhc.pitch.amplitude_deg;
    cell(tr, hhcSummary(it.hhc.pitch.hhc));
    cell(tr, sig(it.hhc.mean.thrust_n)).dataset.value = it.hhc.mean.thrust_n;
    cell(tr, sig(it.hhc.mean.power_w)).dataset.value = it.hhc.mean.power_w;
    cell(tr, expo(it.hhc.vibration.j)).dataset.value = it.hhc.vibration.j;
    cell(tr, expo(it.hhc.vibration.v)).dataset.value = it.hhc.vibration.v;
    cell(tr, pct(it.base.vibration.j, it.hhc.vibration.j));
  });
  $('compare_result').scrollIntoView({block: 'start'});
}

// ---------- start ----------

async function init() {
  useTokenField($('token'));
  for (const [v, label] of OPT_METHODS) $('opt_method').appendChild(el('option', {value: v, text: label}));
  fillChoices($('aero_model'), AERO_CHOICES, '/model/aerodynamics');
  $('aero_model').value = 'attached';
  fillChoices($('ds_formulation'), DS_FORMULATIONS, '/model/dynamic_stall/formulation');
  fillChoices($('ds_f_st'), DS_FST, '/model/dynamic_stall/f_st');
  $('aero_model').addEventListener('change', () => { showAeroFields(); changed(); });
  showAeroFields();
  await addHhcRow({harmonic: 3, amplitude_deg: 2, phase_deg: 10});
  document.querySelectorAll('input[name=hhc_mode]').forEach((r) => r.addEventListener('change', () => {
    $('optimise_box').hidden = document.querySelector('input[name=hhc_mode]:checked').value !== 'optimise';
  }));
  $('form').addEventListener('input', (ev) => {
    if (ev.target.id === 'token') return;
    if (ev.target.matches('input[data-pointer]') && specOf(ev.target)) {
      const r = readField(ev.target, {what: 'harmonic'});
      setError(ev.target, r.error || '');
    }
    changed();
  });
  $('form').addEventListener('submit', (ev) => { ev.preventDefault(); predict(); });
  $('order').addEventListener('click', order);
  $('optimise').addEventListener('click', optimise);
  $('add_hhc').addEventListener('click', async () => {
    const used = new Set(hhcRowsEls().map((tr) => Number(tr.querySelector('input[data-col=harmonic]').value)));
    let n = 1;
    while (used.has(n)) ++n;
    await addHhcRow({harmonic: n, amplitude_deg: 0, phase_deg: 0});
    changed();
  });
  $('extras_drop').addEventListener('click', () => { state.extras = null; showExtras(); changed(); });
  $('more').addEventListener('click', () => loadCams(false));
  $('token').addEventListener('change', () => { loadCams(true); loadAerofoils(); });
  $('compare_go').addEventListener('click', compare);
  for (const b of document.querySelectorAll('#part [data-view]')) b.addEventListener('click', () => state.part && state.part.setView(b.dataset.view));
  exportButtons($('summary_head'), {csv: $('summary'), name: 'prediction-summary'});
  exportButtons($('bars_head'), {svg: $('bars'), name: 'hub-force-harmonics'});
  exportButtons($('pitch_head'), {svg: $('pitch_plot'), name: 'pitch-schedule'});
  exportButtons($('lift_head'), {svg: $('lift_plot'), name: 'lift-loop'});
  exportButtons($('vortex_history_head'), {svg: $('vortex_plot'), name: 'vortex-time-history'});
  $('flow_frame').addEventListener('input', () => showFlowFrame(Number($('flow_frame').value)).catch((e) => status($('status'), e.message, 'bad')));
  exportButtons($('checks_head'), {csv: $('checks'), name: 'cam-checks'});
  exportButtons($('cmp_table_head'), {csv: $('cmp_table'), name: 'comparison'});
  exportButtons($('cmp_pitch_head'), {svg: $('cmp_pitch'), name: 'pitch-schedules-compared'});
  exportButtons($('cmp_dtheta_head'), {svg: $('cmp_dtheta'), name: 'delta-theta-compared'});
  exportButtons($('cmp_harmonics_head'), {svg: $('cmp_harmonics'), name: 'harmonics-compared'});
  refresh();
  try {
    const n = await bindLimits($('form'));
    state.contract = await loadContract();
    // The choices the contract has, its defaults chosen (the form opens on the attached model).
    fillChoices($('aero_model'), AERO_CHOICES, '/model/aerodynamics');
    $('aero_model').value = 'attached';
    fillChoices($('ds_formulation'), DS_FORMULATIONS, '/model/dynamic_stall/formulation');
    fillChoices($('ds_f_st'), DS_FST, '/model/dynamic_stall/f_st');
    $('form').dataset.bound = String(n);
  } catch (e) {
    status($('status'), `The service's field limits did not load (${e.message}); the service checks every value itself.`, 'bad');
  }
  state.ready = true;
  document.body.dataset.ready = 'true';
  refresh();
  loadCams(true);
  loadAerofoils();
}

init();
