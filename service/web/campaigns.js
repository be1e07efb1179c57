// The campaign page: stored campaigns, their runs (measured vs model, per z component and as the 4/Rev
// magnitude), one run's reduced record, the perturbation cams, the identified matrix next to the model's,
// the single step's predicted z, and the next cam; the confirmation cams around the optimum and their runs'
// J against amplitude next to the model's; the closed-loop controller (its settings, the convergence chart with
// the predicted next run and its band) and simulated campaigns of several strategies side by side; the rig's
// stored calibrations (calibrations.js). Runs are added
// from a record (with optional tare records before and after) and deleted when posted by mistake. Charts, CSV, the service calls and the field limits (the contract's) come
// from the shared modules; every action's outcome is shown beside its button and field.
import {$, el, cell, headCell, link, useTokenField, status, act, FieldError} from './common.js';
import {call} from './lib/api.js';
import {bindLimits, readField, readNumber, setError, clearErrors, validateFields} from './lib/forms.js';
import {loadContract, schemaAt} from './lib/contract.js';
import {parseCsv, missingColumns, csvNumber} from './lib/csv.js';
import {Chart, draw, extent, tip} from './lib/charts.js';
import {exportButtons} from './lib/files.js';
import {AXES, connect, loadCalibrations, fillCalibrationSelects, describeCalibrationFile, createCalibration, showCalibration,
        drawCalibrationTable, closeCalibration, redrawShown} from './calibrations.js';
import {isNum, expo, sig, fixed, pm, norm, shortTime} from './lib/format.js';

let current = null;     // the campaign shown
let cursor = null;      // next page of the list
let selectedRun = null; // id of the run whose details are shown
let runDetail = null;   // the GET .../runs/{id} document of the selected reduced run
let detailSeq = 0;      // discards run details that arrive after another run was chosen
let contract = null;

const CONDITION_WARN = 100;     // condition number of the perturbation inputs above which the fit is fragile
const RESIDUAL_WARN = 0.1;      // residual rms above this fraction of the baseline's rms z entry

function banner(text) {
  $('banner').textContent = text || '';
  $('banner').hidden = !text;
}

// Page-level work (loading the list, showing a campaign): a failure goes to the banner at the top.
async function guarded(fn) {
  try {
    banner('');
    await fn();
  } catch (e) {
    banner(e.message);
  } finally {
    refreshButtons();
  }
}

// An action: buttons held while it runs, its outcome in `where` beside the button, field errors (the
// page's and the service's) at their fields under `fields`, and a pointer at /runs/i marks that run's row.
function action(fn, {buttons, where, fields, busyText}) {
  for (const tr of document.querySelectorAll('#runs tr.bad')) tr.classList.remove('bad');
  if (fields) clearErrors(fields);
  return act(fn, {buttons, where, fields, busyText, after: refreshButtons, onProblem: (p) => {
    const m = p.pointer && p.pointer.match(/^\/runs\/(\d+)/);
    if (m) $('runs').tBodies[0].rows[Number(m[1])]?.classList.add('bad');
  }});
}

const hhcText = (hhc) => (hhc || []).map((h) => `${h.harmonic}: ${h.sine_deg.toFixed(2)}, ${h.cosine_deg.toFixed(2)}`).join('; ') || '—';

// The add-run form's syntax, exact numbers: "3: 2, 0; 6: 0, 1".
const hhcField = (hhc) => (hhc || []).map((h) => `${h.harmonic}: ${h.sine_deg}, ${h.cosine_deg}`).join('; ');

// "ctx_s_4" -> "C_Tx, sine part of the 4/Rev harmonic"
function describeLabel(label) {
  const m = /^ct([xy])_([sc])_(\d+)$/.exec(label);
  if (!m) return label;
  return `C_T${m[1]}, ${m[2] === 's' ? 'sine' : 'cosine'} part of the ${m[3]}/Rev harmonic (non-dimensional)`;
}

const runName = (r, i) => `${i + 1} ${r.kind}${r.reduced ? ' (record)' : ''}`;

// ---------- which buttons can work now ----------

function refreshButtons() {
  const why = (id, text) => { $(id).textContent = text; $(id).hidden = !text; };
  $('create').disabled = $('new_name').value.trim() === '' || busy($('create'));
  const calFiles = ['fx', 'fy', 'mz'].filter((a) => $('cal_file_' + a).files.length).length;
  const calName = $('cal_name').value.trim() !== '';
  $('cal_create').disabled = !calName || !calFiles || busy($('cal_create'));
  why('cal_why', !calName && !calFiles ? 'Give a name and choose at least one table.' : !calName ? 'Give the calibration a name.' : !calFiles ? 'Choose at least one table (Fx, Fy or Mz).' : '');
  if (!current) return;
  const typedZ = runSource() === 'z';
  const ready = typedZ ? $('run_z').value.trim() !== '' : $('run_file').files.length > 0;
  $('add_run').disabled = !ready || busy($('add_run'));
  why('add_run_why', ready ? '' : typedZ ? 'Type the measured z first.' : 'Choose the record file first.');
  const baselines = current.runs.filter((r) => r.kind === 'baseline').length;
  const perturbations = current.runs.filter((r) => r.kind === 'perturbation').length;
  const k = current.controller;
  const needsPerturbations = !k || k.start === 'perturbations';
  const canIdentify = baselines > 0 && (!needsPerturbations || perturbations > 0);
  for (const id of ['identify', 'order_next']) $(id).disabled = !canIdentify || busy($(id));
  why('ident_why', canIdentify ? '' : !needsPerturbations ? 'The controller needs a baseline run (no HHC) first.'
    : `An identification needs a baseline run and perturbation runs (this campaign has ${baselines} baseline and ${perturbations} perturbation run${perturbations === 1 ? '' : 's'}).`);
  $('loop_set').disabled = busy($('loop_set'));
  $('simulate').disabled = busy($('simulate'));
  $('order_perturbation').disabled = !current.harmonics.length || busy($('order_perturbation'));
  const confReady = $('conf_phase').value.trim() !== '' && $('conf_amplitudes').value.trim() !== '';
  $('order_confirmation').disabled = !confReady || busy($('order_confirmation'));
  why('conf_why', confReady ? '' : 'Give the phase and the amplitudes (an identification fills them in from its single step).');
}

const busy = (b) => b.getAttribute('aria-busy') === 'true';

// ---------- the list ----------

async function loadList(reset) {
  if (reset) { cursor = null; $('campaign_list').tBodies[0].textContent = ''; }
  const page = await call('GET', '/v1/campaigns?limit=20' + (cursor ? '&cursor=' + cursor : ''));
  for (const c of page.items) {
    const tr = el('tr', {dataset: {id: c.id}});
    const a = link('#' + c.id, c.name);
    a.addEventListener('click', (ev) => { ev.preventDefault(); history.replaceState(null, '', '#' + c.id); guarded(() => show(c.id, {scroll: true})); });
    cell(tr, '').appendChild(a);
    cell(tr, c.id);
    cell(tr, String(c.run_count));
    $('campaign_list').tBodies[0].appendChild(tr);
  }
  cursor = page.next_cursor;
  $('more').hidden = !cursor;
  $('campaigns_empty').hidden = $('campaign_list').tBodies[0].rows.length > 0;
}

// The typed members of an air object (pressure, temperature): a field left empty is not sent, so that the
// service's own default (or the campaign's air) applies and the reduction says where its air came from.
function typedAir(pressure, temperature) {
  const air = {};
  for (const [k, input] of [['pressure_pa', pressure], ['temperature_k', temperature]]) {
    if (input.value.trim() === '') continue;
    const r = readNumber(input);
    if (r.error) throw new FieldError(input, r.error);
    air[k] = r.value;
  }
  return Object.keys(air).length ? air : null;
}

async function create() {
  const name = $('new_name').value.trim();
  if (!name) throw new FieldError($('new_name'), 'give the campaign a name');
  if (!validateFields($('new_box'))) {
    const bad = $('new_box').querySelector('input.invalid');
    throw new FieldError(bad, bad.nextElementSibling.textContent);
  }
  const harmonics = readField($('new_harmonics'), {what: 'harmonic'});
  if (harmonics.error) throw new FieldError($('new_harmonics'), harmonics.error);
  const body = {
    name,
    case: {operating_point: {rpm: readNumber($('new_rpm')).value, pitch: {amplitude_deg: readNumber($('new_amplitude')).value}}},
    harmonics: harmonics.value,
  };
  const air = typedAir($('new_air_pressure'), $('new_air_temperature'));
  if (air) body.case.air = air;
  const calibration = $('new_calibration').value;
  if (calibration) body.calibration = calibration;
  const c = await call('POST', '/v1/campaigns', JSON.parse(JSON.stringify(body)));
  await loadList(true);
  history.replaceState(null, '', '#' + c.id);
  await show(c.id, {scroll: true});
  status($('create_status'), `Campaign "${c.name}" created: it is shown on the right${innerWidth < 900 ? ' (below)' : ''}.`, 'ok');
}

// ---------- charts ----------

// Amplitude of the 4/Rev hub force: sqrt of the sum of squares of the ct?_?_4 entries.
function fourPerRev(vib) {
  let s = 0;
  vib.labels.forEach((l, i) => { if (/_4$/.test(l)) s += vib.z[i] ** 2; });
  return Math.sqrt(s);
}

function drawBars(host, runs) {
  if (!runs.length) { host.textContent = 'no runs yet'; return; }
  const a = runs.map((r) => fourPerRev(r.measured)), b = runs.map((r) => fourPerRev(r.model));
  const c = new Chart(host, {title: '4/Rev hub force harmonic, measured vs model, per run', legend: [['measured', 'bar-base'], ['model', 'bar-hhc']], height: 240});
  const p = c.panel().x(0, runs.length).y(...extent([...a, ...b], {withZero: true}));
  p.axisY('|C_T| at 4/Rev');
  const names = runs.map((r, i) => `${i + 1} ${r.kind.slice(0, 4)}`);
  p.groupedBars(names, [{name: 'measured', values: a, cls: 'bar-base'}, {name: 'model', values: b, cls: 'bar-hhc'}],
                {describe: (cat, s, v) => `run ${cat} ${s.name} ${v.toExponential(3)}`});
  p.categories(names);
  c.xLabel('run');
}

// Signed grouped bars: one group per label, one bar per series ({name, values, cls}).
function drawGrouped(host, labels, series, title) {
  host.textContent = '';
  if (!labels.length) return;
  const c = new Chart(host, {title, legend: series.map((s) => [s.name, s.cls]), height: 300, margin: {b: 66, l: 62}});
  const p = c.panel().x(0, labels.length).y(...extent(series.flatMap((s) => s.values), {withZero: true}));
  p.axisY('z entry');
  p.groupedBars(labels, series);
  p.categories(labels, {rotate: true});
}

// Phase-averaged channels, one panel each, sharing the azimuth axis: mean line and ±scatter band.
function drawPhaseAverage(host, panels) {
  const panelH = 150, gap = 26;
  const c = new Chart(host, {title: 'Phase-averaged hub forces against azimuth, mean ± 1 standard deviation over revolutions',
                             height: 12 + panels.length * panelH + (panels.length - 1) * gap + 40, margin: {l: 66}});
  panels.forEach((pp, k) => {
    const {azimuth_deg: az, mean} = pp.pa;
    const sc = pp.pa.scatter || mean.map(() => 0);
    const p = c.panel({top: c.m.t + k * (panelH + gap), height: panelH - 8}).x(0, 360)
      .y(...extent([...mean.map((v, i) => v - sc[i]), ...mean.map((v, i) => v + sc[i])]));
    p.axisY(`${pp.name} (${pp.unit})`);
    p.axisX({ticks: [0, 90, 180, 270, 360], labels: k === panels.length - 1, format: String});
    tip(p.band(az, mean.map((v, i) => v - sc[i]), mean.map((v, i) => v + sc[i]), 'band ' + pp.cls), `${pp.name} mean ± 1 standard deviation`);
    p.line(az, mean, 'trace ' + pp.cls);
  });
  c.xLabel('azimuth (deg)');
}

// ---------- one campaign ----------

const CASE_LABELS = {
  '/operating_point/rpm': 'speed (RPM)', '/operating_point/pitch/amplitude_deg': 'nominal pitch amplitude (deg)',
  '/operating_point/pitch/eccentricity_mm': 'eccentricity (mm)', '/operating_point/pitch/phase_deg': 'eccentric phase (deg)',
  '/rotor/radius_m': 'radius (m)', '/rotor/span_m': 'span (m)', '/rotor/chord_m': 'chord (m)', '/rotor/blade_count': 'blades',
};

// The campaign's case as a table: every member the contract has for the operating point and the rotor, the
// value given or the contract's default (marked), then whatever else the case gives.
function drawCase(c) {
  const t = $('case_table');
  t.textContent = '';
  const head = t.createTHead().insertRow();
  for (const h of ['member', 'value', '']) headCell(head, h, {scope: 'col'});
  const body = t.createTBody();
  const given = new Map();
  const walk = (o, p) => {
    for (const [k, v] of Object.entries(o || {})) {
      if (v && typeof v === 'object' && !Array.isArray(v)) walk(v, p + '/' + k); else given.set(p + '/' + k, v);
    }
  };
  walk(c.case, '');
  const shown = new Set();
  const row = (pointer, value, note, dflt) => {
    const tr = body.insertRow();
    tr.dataset.pointer = pointer;
    headCell(tr, CASE_LABELS[pointer] || pointer.slice(1).replace(/\//g, ' › ').replace(/_/g, ' '), {scope: 'row'});
    const td = cell(tr, Array.isArray(value) ? value.join(', ') : String(value), dflt ? 'default' : '');
    td.dataset.value = JSON.stringify(value);
    cell(tr, note, dflt ? 'default' : '');
    shown.add(pointer);
  };
  const members = (root, prefix) => {
    const s = contract && schemaAt(contract, 'CampaignCase', prefix);
    if (!s || !s.properties) return;
    for (const [k, sub] of Object.entries(s.properties)) {
      const p = `${prefix}/${k}`;
      const ss = schemaAt(contract, 'CampaignCase', p);
      if (ss && ss.properties) { members(root, p); continue; }
      if (given.has(p)) row(p, given.get(p), 'given');
      else if (ss && ss.default !== undefined) row(p, ss.default, 'default', true);
    }
  };
  members(c.case, '/operating_point');
  members(c.case, '/rotor');
  for (const [p, v] of given) if (!shown.has(p)) row(p, v, 'given');
}

function campaignCaseText(c) {
  const op = (c.case && c.case.operating_point) || {};
  const parts = [];
  if (isNum(op.rpm)) parts.push(`${op.rpm} RPM`);
  if (op.pitch && isNum(op.pitch.amplitude_deg)) parts.push(`pitch amplitude ${op.pitch.amplitude_deg} deg`);
  return parts.join(' · ');
}

async function show(id, {scroll = false} = {}) {
  const c = await call('GET', '/v1/campaigns/' + id);
  const sameCampaign = current && current.id === c.id;
  current = c;
  $('detail').hidden = false;
  $('identification').hidden = true;
  $('next_cam').hidden = true;
  singleStep = null;
  $('campaign_title').textContent = c.name;
  $('campaign_case').textContent = `${c.id} · created ${shortTime(c.created_at)} · harmonics ${c.harmonics.map((n) => n + '/Rev').join(', ')}` +
    (campaignCaseText(c) ? ' · ' + campaignCaseText(c) : '');
  drawCase(c);
  showCampaignCalibration(c);
  showMassMoment(c.mass_moment);  // the last identification's, as stored with the campaign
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
    for (const s of ['run_status', 'pert_status', 'ident_status', 'conf_status', 'delete_status']) status($(s), '');
  }
  fillHarmonicSelect($('pert_harmonic'), c.harmonics);
  fillHarmonicSelect($('conf_harmonic'), c.harmonics);

  const body = $('runs').tBodies[0];
  body.textContent = '';
  for (const [i, r] of c.runs.entries()) {
    const tr = el('tr', {dataset: {id: r.id}, tabindex: '0', title: 'show this run', 'aria-label': `run ${runName(r, i)}: show its details`});
    cell(tr, r.kind + (r.reduced ? ' (record)' : '')).dataset.label = 'kind';
    cell(tr, hhcText(r.hhc)).dataset.label = 'hhc';
    cell(tr, r.cam_id || '—', 'mono').dataset.label = 'cam';
    cell(tr, r.measured.j.toExponential(3)).dataset.label = 'J measured';
    cell(tr, r.model.j.toExponential(3)).dataset.label = 'J model';
    const open = () => guarded(() => selectRun(r.id));
    tr.addEventListener('click', open);
    tr.addEventListener('keydown', (ev) => { if (ev.key === 'Enter' || ev.key === ' ') { ev.preventDefault(); open(); } });
    body.appendChild(tr);
  }
  $('runs_empty').hidden = c.runs.length > 0;
  showCampaignCams(c);
  if (!sameCampaign) {
    loopStep = null;
    $('sim_result').hidden = true;
    for (const s of ['loop_status', 'sim_status']) status($(s), '');
  }
  showLoopSettings(c);
  drawLoop();
  if (selectedRun && !c.runs.some((r) => r.id === selectedRun)) { selectedRun = null; $('run_detail').hidden = true; }
  markSelected();
  fillZRunSelect();
  drawComponents();
  draw($('bars'), (host) => drawBars(host, current.runs));
  refreshButtons();
  refreshConfirmation();  // not awaited: the model curve follows on its own
  if (scroll && innerWidth < 900) $('detail').scrollIntoView({block: 'start'});
  if (selectedRun) await selectRun(selectedRun);
}

// Every cam ordered from the campaign, in order (stored with it: they are here after a reload), each with
// what it is for, its inputs, when it was ordered, its files, and a button that makes it the next run's cam.
const CAM_KINDS = {perturbation: 'perturbation', confirmation: 'confirmation', single_step: 'single step (next cam)'};
const RUN_KIND_OF_CAM = {perturbation: 'perturbation', confirmation: 'other', single_step: 'optimum'};
function showCampaignCams(c) {
  const tb = $('campaign_cams').tBodies[0];
  tb.textContent = '';
  for (const k of c.cams || []) {
    const tr = tb.insertRow();
    tr.dataset.cam = k.cam_id;
    tr.dataset.kind = k.kind;
    cell(tr, String(k.position + 1)).dataset.label = '#';
    cell(tr, CAM_KINDS[k.kind] + (k.component ? ` (${k.component})` : '')).dataset.label = 'kind';
    cell(tr, k.amplitude_deg === undefined ? '—' : String(k.amplitude_deg) + (k.phase_deg === undefined ? '' : ` at ${sig(k.phase_deg, 4)}°`)).dataset.label = 'amplitude (deg)';
    cell(tr, hhcText(k.hhc)).dataset.label = 'hhc';
    cell(tr, k.cam_id, 'mono').dataset.label = 'cam';
    cell(tr, shortTime(k.created_at)).dataset.label = 'ordered';
    const files = cell(tr, '', 'downloads');
    files.dataset.label = 'files';
    if (k.stored) {
      files.append(link(k.links.stl, 'STL', {download: true, cls: 'stl'}), ' ');
      if (k.links['3mf']) files.append(link(k.links['3mf'], '3MF', {download: true, cls: 'threemf'}), ' ');
      files.append(link(k.links.preview, 'preview', {blank: true, cls: 'preview'}), ' ',
                   link(k.links.departure, 'departure', {blank: true, cls: 'departure'}), ' ',
                   link(k.links.dxf, 'DXF', {download: true, cls: 'dxf'}));
    } else {
      files.textContent = 'deleted from the store';
    }
    const use = el('button', {type: 'button', class: 'small use', text: 'Use for the next run', title: 'fill the add-run form with this cam and its inputs'});
    use.addEventListener('click', () => prefillRun({hhc: k.hhc, cam: {id: k.cam_id}}, RUN_KIND_OF_CAM[k.kind]));
    cell(tr, '').appendChild(use);
  }
  $('campaign_cams').hidden = !(c.cams || []).length;
  $('cams_empty').hidden = (c.cams || []).length > 0;
}

// After ordering cams: the campaign's list of cams as stored now.
async function refreshCams() {
  if (!current) return;
  const id = current.id;
  const c = await call('GET', '/v1/campaigns/' + id);
  if (!current || current.id !== id) return;
  current.cams = c.cams;
  showCampaignCams(current);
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
  redrawShown();  // the campaign's harmonic frequencies on it
}

function markSelected() {
  for (const tr of $('runs').tBodies[0].rows) tr.classList.toggle('selected', tr.dataset.id === selectedRun);
}

// ---------- z per component ----------

function fillZRunSelect() {
  const sel = $('z_run');
  const kept = selectedRun || sel.value;
  sel.textContent = '';
  current.runs.forEach((r, i) => sel.appendChild(el('option', {value: r.id, text: runName(r, i)})));
  if (current.runs.some((r) => r.id === kept)) sel.value = kept;
  else if (current.runs.length) sel.value = current.runs[current.runs.length - 1].id;
}

function drawComponents() {
  const runs = current.runs;
  const t = $('components');
  t.tHead.textContent = '';
  t.tBodies[0].textContent = '';
  draw($('z_plot'), drawZPlot);
  if (!runs.length) return;
  const labels = runs[0].model.labels;
  const h1 = t.tHead.insertRow(), h2 = t.tHead.insertRow();
  headCell(h1, 'component', {rowspan: 2, scope: 'col'});
  runs.forEach((r, i) => {
    const th = headCell(h1, runName(r, i), {colspan: 2, title: r.id, scope: 'colgroup'});
    th.className = 'group';
    headCell(h2, 'measured', {scope: 'col'});
    headCell(h2, 'model', {scope: 'col'}).className = 'model';
  });
  labels.forEach((label, k) => {
    const tr = t.tBodies[0].insertRow();
    tr.dataset.label = label;
    const td = cell(tr, label, 'label');
    td.title = describeLabel(label);
    if (/_4$/.test(label)) tr.className = 'four';
    for (const r of runs) {
      const a = r.measured.z[k], b = r.model.z[k];
      cell(tr, expo(a), 'group-start').dataset.value = a;
      const mc = cell(tr, expo(b), 'model');
      mc.dataset.value = b;
      if (isNum(a) && isNum(b)) mc.title = `measured − model ${expo(a - b, 2)}`;
    }
  });
}

function drawZPlot(host) {
  const r = current && current.runs.find((x) => x.id === $('z_run').value);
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
  headCell(tr, name, {scope: 'row'});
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
  if ($('z_run').value !== id) { $('z_run').value = id; draw($('z_plot'), drawZPlot); }
  const i = current.runs.indexOf(r);
  $('run_detail').hidden = false;
  status($('delete_status'), '');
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
    $('run_cam_departure').href = `/v1/cams/${r.cam_id}/departure.svg`;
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
  if (panels.length) draw($('phase_plot'), (host) => drawPhaseAverage(host, panels));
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
  for (const h of ['n', 'frequency (Hz)', `sine (${unit})`, `cosine (${unit})`, `amplitude (${unit})`, 'phase (deg)']) headCell(head, h, {scope: 'col'});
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
  for (const h of ['n', 'frequency (Hz)', `amplitude (${unit})`, 'phase (deg)', '|H|', '∠H (deg)', 'flag']) headCell(chead, h, {scope: 'col'});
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

// A list field's amplitudes in degrees (the contract's range for each), or a FieldError.
function amplitudes(input, what) {
  const r = readField(input, {what: `${what} amplitude`});
  if (r.error) throw new FieldError(input, r.error);
  return r.value;
}

// The label and notes of a cam order (each only when typed in): the service checks them as POST /v1/cams does.
function labelOf(prefix) {
  const out = {};
  const label = $(prefix + '_label').value, notes = $(prefix + '_notes').value;
  if (label.trim()) out.label = label;
  if (notes.trim()) out.notes = notes;
  return out;
}

function numberOf(input) {
  const r = readNumber(input);
  if (r.error) throw new FieldError(input, r.error);
  return r.value;
}

// The options of a harmonic select: the campaign's harmonics, the choice kept when it is one of them.
function fillHarmonicSelect(sel, harmonics) {
  const kept = sel.value;
  sel.textContent = '';
  for (const n of harmonics) sel.appendChild(el('option', {value: String(n), text: `${n}/Rev`}));
  if (harmonics.map(String).includes(kept)) sel.value = kept;
}

// The last cells of a row of ordered cams (perturbation and confirmation items): the cam id, its files
// and a button that fills the add-run form with the cam and its inputs as a run of `kind`.
function camCells(tr, item, kind) {
  tr.dataset.cam = item.cam.id;
  const id = cell(tr, item.cam.id, 'mono');
  id.dataset.label = 'cam';
  if (item.cam.label) id.append(el('br'), el('span', {class: 'cam-label-text', text: item.cam.label}));
  const files = cell(tr, '', 'downloads');
  files.dataset.label = 'files';
  files.append(link(item.cam.links.stl, 'STL', {download: true, cls: 'stl'}), ' ');
  if (item.cam.links['3mf']) files.append(link(item.cam.links['3mf'], '3MF', {download: true, cls: 'threemf'}), ' ');
  files.append(link(item.cam.links.preview, 'preview', {blank: true, cls: 'preview'}), ' ',
               link(item.cam.links.departure, 'departure', {blank: true, cls: 'departure'}), ' ',
               link(item.cam.links.dxf, 'DXF', {download: true, cls: 'dxf'}));
  const use = el('button', {type: 'button', class: 'small use', text: 'Use for the next run', title: 'fill the add-run form with this cam and its inputs'});
  use.addEventListener('click', () => prefillRun(item, kind));
  cell(tr, '').appendChild(use);
}

async function orderPerturbation() {
  if (!current) return;
  const body = {
    harmonic: Number($('pert_harmonic').value),
    amplitudes_deg: amplitudes($('pert_amplitudes'), 'perturbation'),
    cam: {bearing_od_mm: numberOf($('pert_od'))},
    ...labelOf('pert'),
  };
  const campaignId = current.id;
  const doc = await call('POST', current.links.perturbation_cams, body);
  if (!current || current.id !== campaignId) return;
  const tb = $('perturbation_items').tBodies[0];
  tb.textContent = '';
  for (const item of doc.items) {
    const tr = tb.insertRow();
    cell(tr, item.component).dataset.label = 'component';
    cell(tr, String(item.amplitude_deg)).dataset.label = 'amplitude (deg)';
    cell(tr, hhcText(item.hhc)).dataset.label = 'hhc';
    camCells(tr, item, 'perturbation');
  }
  $('perturbation_items').hidden = false;
  await refreshCams();
  status($('pert_status'), `${doc.items.length} cams stored (sine and cosine per amplitude).`, 'ok');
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
const AMP_EPS = 1e-9;           // an input smaller than this (deg) is no input

// The largest HHC input amplitude the service takes (the contract's HarmonicInput maximum).
const hhcMaxDeg = () => (contract ? schemaAt(contract, 'PerformanceRequest', '/hhc/0/amplitude_deg').maximum : Infinity);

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
  const r = readNumber($('conf_phase'));
  return r.error || r.value === undefined ? NaN : r.value;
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
  const amps = all.filter((a) => a > 0 && a <= hhcMaxDeg());
  $('conf_amplitudes').value = amps.join(', ');
  $('conf_source').textContent = `Prefilled from the single step: ${h.harmonic}/Rev, ${fixed(h.amplitude_deg)} deg at phase ${fixed(h.phase_deg)} deg; ` +
    `amplitudes ${CONFIRM_FACTORS.join(', ')} × ${fixed(h.amplitude_deg)} deg` +
    (amps.length < all.length ? ` (those above ${hhcMaxDeg()} deg left out)` : '') + '.';
  refreshButtons();
}

async function orderConfirmation() {
  if (!current) return;
  const phase = readNumber($('conf_phase'));
  if (phase.error || phase.value === undefined) throw new FieldError($('conf_phase'), phase.error || 'give the constant phase in degrees (an identification fills in the single step\'s)');
  const body = {
    harmonic: Number($('conf_harmonic').value),
    phase_deg: phase.value,
    amplitudes_deg: amplitudes($('conf_amplitudes'), 'confirmation'),
    cam: {bearing_od_mm: numberOf($('conf_od'))},
    ...labelOf('conf'),
  };
  const campaignId = current.id;
  const doc = await call('POST', current.links.confirmation_cams, body);
  if (!current || current.id !== campaignId) return;  // another campaign is shown now
  const tb = $('confirmation_items').tBodies[0];
  tb.textContent = '';
  for (const item of doc.items) {
    const tr = tb.insertRow();
    tr.dataset.amplitude = String(item.amplitude_deg);
    cell(tr, String(item.amplitude_deg)).dataset.label = 'amplitude (deg)';
    cell(tr, hhcText(item.hhc)).dataset.label = 'hhc';
    camCells(tr, item, 'other');
  }
  $('confirmation_items').hidden = false;
  await refreshCams();
  status($('conf_status'), `${doc.items.length} confirmation cams stored.`, 'ok');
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
    const typed = $('conf_amplitudes').value.split(',').map((s) => csvNumber(s)).filter((v) => v > 0 && v <= hhcMaxDeg());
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

let confCurve = null;  // the model curve of the plot on screen

// Redraws the plot: the points at once, then the model curve as it is computed (a newer redraw wins).
async function drawConfirmation() {
  const seq = ++confSeq;
  if (!current) return;
  const d = confirmationData();
  const canCurve = Number.isFinite(d.phase) && d.aMax > 0;
  confCurve = null;
  draw($('conf_plot'), (host) => drawConfirmationPlot(host, d, confCurve));
  $('conf_note').textContent = !Number.isFinite(d.phase) ? 'Give the phase (an identification fills in the single step\'s) for the runs on the line and the model curve.'
    : canCurve ? 'Computing the model curve…' : 'No amplitude to plot yet: give the amplitudes or add runs.';
  if (!canCurve) return;
  const caseDoc = current.case || {};
  const top = Math.min(hhcMaxDeg(), CONFIRM_CURVE_SPAN * d.aMax);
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
  confCurve = curve;
  draw($('conf_plot'), (host) => drawConfirmationPlot(host, d, confCurve));
  $('conf_note').textContent = `${d.points.length} run${d.points.length === 1 ? '' : 's'} at ${d.n}/Rev, phase ${fixed(d.phase)} ± ${CONFIRM_PHASE_TOL} deg` +
    ' (the baseline at amplitude 0); the curve is the model\'s J at that phase.';
}

// Called after anything the plot depends on changed; problems go beside the confirmation form.
function refreshConfirmation() {
  clearTimeout(confTimer);
  confTimer = null;
  return act(drawConfirmation, {where: $('conf_status')});
}

// For typing in the phase and amplitude fields: one redraw once the typing pauses.
function refreshConfirmationSoon() {
  clearTimeout(confTimer);
  confTimer = setTimeout(refreshConfirmation, 300);
}

const KIND_CLASS = {baseline: 'baseline', optimum: 'optimum', perturbation: 'perturbation', other: 'other'};

function drawConfirmationPlot(host, d, curve) {
  const title = `Measured J against HHC amplitude at ${d.n}/Rev, phase ${isNum(d.phase) ? fixed(d.phase) : '—'} deg, and the model's J(A)`;
  const c = new Chart(host, {title, className: 'confirmation', height: 300, margin: {l: 66, b: 44},
                             legend: [['baseline', 'conf-point baseline', 'dot'], ['confirmation run', 'conf-point other', 'dot'],
                                      ['optimum run', 'conf-point optimum', 'dot'], ['model', 'conf-model key', 'line']]});
  const curveTop = curve && curve.length ? curve[curve.length - 1][0] : 0;
  let x1 = Math.max(d.aMax, curveTop, ...d.points.map((p) => p.amplitude));
  if (!(x1 > 0)) x1 = 1;
  const js = d.points.map((p) => p.j).concat(curve ? curve.map((q) => q[1]) : []).filter(isNum);
  const p = c.panel().x(0, x1, {nice: true}).y(...extent(js, {withZero: true}));
  p.axisY('J = zᵀz (non-dimensional)');
  p.axisX();
  if (d.step) {
    const off = isNum(d.phase) ? phaseGap(d.step.phase_deg, d.phase, d.n) : NaN;
    tip(p.vline(d.step.amplitude_deg, 'conf-step', {'data-amplitude': d.step.amplitude_deg}),
        `single step: ${fixed(d.step.amplitude_deg)} deg at phase ${fixed(d.step.phase_deg)} deg` + (off > CONFIRM_PHASE_TOL ? ` (${fixed(off, 1)} deg off the phase plotted)` : ''));
    p.text(p.sx(d.step.amplitude_deg) + 4, p.top + 10, `single step ${fixed(d.step.amplitude_deg)} deg`);
  }
  if (curve && curve.length)
    tip(p.line(curve.map((q) => q[0]), curve.map((q) => q[1]), 'conf-model', {'data-count': curve.length}), `model J(A) at phase ${fixed(d.phase)} deg`);
  for (const pt of d.points) {
    tip(p.dot(pt.amplitude, pt.j, 4.5, `conf-point ${KIND_CLASS[pt.run.kind] || 'other'}`, {'data-run': pt.run.id, 'data-amplitude': pt.amplitude, 'data-j': pt.j}),
        `run ${runName(pt.run, pt.index)}: amplitude ${fixed(pt.amplitude)} deg, measured J ${expo(pt.j)}, model J ${expo(pt.run.model.j)}`);
  }
  if (!d.points.length) c.note('no runs on this line yet');
  c.xLabel(`HHC input amplitude A at ${d.n}/Rev (deg)`);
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
  const head = t.createTHead().insertRow();
  headCell(head, '', {scope: 'col'});
  for (const col of id.columns) headCell(head, col + ' identified', {scope: 'col'});
  if (id.model) for (const col of id.columns) headCell(head, col + ' model', {scope: 'col'}).className = 'model';
  const body = t.createTBody();
  id.rows.forEach((row, i) => {
    if (!/_4$/.test(row)) return;  // the 4/Rev rows carry the vibration
    const tr = body.insertRow();
    headCell(tr, row, {scope: 'row'});
    for (const v of id.matrix[i]) cell(tr, v.toExponential(3)).dataset.value = v;
    if (id.model) for (const v of id.model.matrix[i]) cell(tr, v.toExponential(3), 'model').dataset.value = v;
  });
  $('single_step').textContent = 'Single step: ' + s.inputs.map((h) => `n=${h.harmonic} ${h.amplitude_deg.toFixed(2)} deg at ${h.phase_deg.toFixed(1)} deg`).join(', ') +
    ` · predicted J ${expo(s.predicted_j)} from ${expo(s.baseline_j)} · reduction of J ${(100 * s.reduction.j).toFixed(1)} %, of V ${(100 * s.reduction.v).toFixed(1)} %`;

  // z before and after the step.
  const atStep = id.model && id.model.at_single_step ? id.model.at_single_step.z : null;
  const series = [];
  if (zBase) series.push({name: 'baseline (measured)', values: zBase, cls: 'bar-base'});
  series.push({name: 'predicted', values: s.predicted_z, cls: 'bar-hhc'});
  if (atStep) series.push({name: 'model at the step', values: atStep, cls: 'bar-model'});
  draw($('predicted_plot'), (host) => drawGrouped(host, id.rows, series, 'z per component: baseline and predicted after the single step'));
  const pt = $('predicted');
  pt.tHead.textContent = '';
  pt.tBodies[0].textContent = '';
  pt.tFoot.textContent = '';
  const hr = pt.tHead.insertRow();
  headCell(hr, 'component', {scope: 'col'});
  for (const sr of series) headCell(hr, sr.name, {scope: 'col'});
  id.rows.forEach((row, k) => {
    const tr = pt.tBodies[0].insertRow();
    if (/_4$/.test(row)) tr.className = 'four';
    cell(tr, row, 'label').title = describeLabel(row);
    for (const sr of series) cell(tr, expo(sr.values[k]), sr.cls === 'bar-model' ? 'model' : '').dataset.value = sr.values[k];
  });
  const fr = pt.tFoot.insertRow();
  headCell(fr, 'J = zᵀz', {scope: 'row'});
  if (zBase) cell(fr, expo(s.baseline_j));
  cell(fr, expo(s.predicted_j));
  if (atStep) cell(fr, expo(id.model.at_single_step.j), 'model');
}

// The blade's mass moment m x_g the runs identify (least squares against the aerodynamic model), beside the case's.
function showMassMoment(mm) {
  const p = $('mass_moment');
  p.hidden = !mm;
  if (!mm) return;
  if (mm.status === 'stale') {  // stored with the campaign, for runs since added or deleted
    p.textContent = `Blade mass moment m x_g: ${mm.reason}.`;
    return;
  }
  const used = mm.model === 'identified' ? 'the comparisons use it (total hub load)' : "the comparisons use the case's blade";
  p.textContent = mm.status !== 'identified' ? `Blade mass moment m x_g: not determined (${mm.reason}); ${used}.`
    : `Blade mass moment m x_g from ${mm.runs.length} runs: ${expo(mm.estimate_kg_m)} ± ${expo(mm.ci95_kg_m)} kg m (95 %, sd ${expo(mm.sd_kg_m)})` +
      ` · the case's ${expo(mm.case_kg_m)} kg m · residual rms ${expo(mm.residual_rms)}; ${used}.`;
}

async function identify(order) {
  if (!current) return;
  const body = order ? {order_cam: true, cam: {bearing_od_mm: numberOf($('bearing_od_mm'))}, ...labelOf('next')} : {};
  if ($('ident_mass_moment').value === 'identified') body.mass_moment = 'identified';
  const doc = await call('POST', current.links.identification, body);
  showMassMoment(doc.mass_moment);
  if (doc.controller) {
    loopStep = {campaign: current.id, doc};
    $('identification').hidden = true;
    drawLoop();
  } else {
    showIdentification(doc);
  }
  if (doc.cam) {
    $('next_cam').hidden = false;
    $('next_cam_id').textContent = `Cam ${doc.cam.id} stored, labelled “${doc.cam.label}”.`;
    $('next_stl').href = doc.cam.links.stl;
    $('next_3mf').hidden = !doc.cam.links['3mf'];
    if (doc.cam.links['3mf']) $('next_3mf').href = doc.cam.links['3mf'];
    $('next_svg').href = doc.cam.links.preview;
    $('next_departure').href = doc.cam.links.departure;
    await refreshCams();
  }
  const what = doc.controller ? `The ${doc.controller.identification} controller (${doc.controller.runs_used} runs, ${LOOP_STATUS[doc.controller.status] || doc.controller.status}): its next input is under the convergence chart.`
                              : 'Identified: the matrix and the single step are below.';
  status($('ident_status'), order && doc.cam ? `${what} The next cam ${doc.cam.id} is stored (see Next cam).` : what, 'ok');
}

// ---------- the closed-loop controller: settings, convergence, the next input ----------

let loopStep = null;  // {campaign, doc}: the controller's last answer for the campaign shown
const LOOP_STATUS = {running: 'running', target_reached: 'target reached', no_progress: 'no progress', diverged: 'diverged',
                     iteration_limit: 'iteration limit'};
const IDENTIFICATION_NAME = {fixed: 'fixed model matrix', batch: 'batch least squares', rls: 'recursive least squares', kalman: 'Kalman filter'};

function showLoopSettings(c) {
  const k = c.controller;
  $('loop_identification').value = k ? (k.identification || 'rls') : '';
  if (k) {
    $('loop_start').value = k.start || 'model_matrix';
    $('loop_update').value = k.update || 'deterministic';
    if (isNum(k.measurement_sd)) $('loop_sd').value = String(k.measurement_sd);
  }
  $('loop_current').textContent = k
    ? `Identify runs the ${IDENTIFICATION_NAME[k.identification || 'rls']} from ${k.start === 'perturbations' ? 'perturbation runs' : "the model's matrix"} (${k.update || 'deterministic'} update).`
    : 'Identify runs the one-pass batch identification (the default).';
}

async function setController() {
  const id = $('loop_identification').value;
  if (!id) {
    await call('DELETE', current.links.controller);
    current.controller = null;
  } else {
    const body = {identification: id, start: $('loop_start').value, update: $('loop_update').value};
    const sd = numberOf($('loop_sd'));
    if (sd !== undefined) body.measurement_sd = sd;
    current.controller = (await call('PUT', current.links.controller, body)).controller;
  }
  loopStep = null;
  showLoopSettings(current);
  drawLoop();
  status($('loop_status'), id ? 'Stored with the campaign: Identify now runs this controller.' : 'Back to the batch identification.', 'ok');
}

function loopNext() {
  const k = loopStep && current && loopStep.campaign === current.id ? loopStep.doc.controller : null;
  return k && k.next.status === 'ok' ? k.next : null;
}

function drawLoop() {
  const runs = current ? current.runs : [];
  $('loop_result').hidden = !runs.length;
  if (!runs.length) return;
  draw($('loop_plot'), drawLoopPlot);
  const k = loopStep && loopStep.campaign === current.id ? loopStep.doc.controller : null;
  const n = loopNext();
  $('loop_next').textContent = !k ? 'Identify with a controller to see its predicted next run.'
    : n ? `Next input (${IDENTIFICATION_NAME[k.identification]}, ${LOOP_STATUS[k.status] || k.status}): ` +
          n.inputs.map((h) => `n=${h.harmonic} ${fixed(h.amplitude_deg)} deg at ${fixed(h.phase_deg, 1)} deg (sine ${fixed(h.sine_deg)}, cosine ${fixed(h.cosine_deg)})`).join(', ') +
          ` · predicted J ${expo(n.predicted_j)} ± ${expo(n.predicted_j_sd)} (1σ), V ${expo(n.predicted_v)}` +
          (n.amplitude_limited ? ' · amplitude limited' : '') + (n.step_limited ? ' · step limited' : '')
        : `The controller proposes no input: ${k.next.message}`;
}

function drawLoopPlot(host) {
  const runs = current.runs;
  const n = loopNext();
  const xEnd = runs.length + (n ? 1 : 0);
  const c = new Chart(host, {title: 'Measured J and V per run, and the controller\'s predicted next run', className: 'loop', height: 360,
                             margin: {l: 66, b: 44}, legend: [['measured', 'loop-point', 'dot'], ['predicted next, ±1σ', 'loop-next', 'dot']]});
  const gap = 26, h = (c.ph - gap) / 2;
  const xs = runs.map((r, i) => i + 1);
  const ticks = Array.from({length: xEnd}, (_, i) => i + 1).filter((t) => xEnd <= 12 || t % Math.ceil(xEnd / 10) === 0);
  const jLo = n ? Math.max(0, n.predicted_j - n.predicted_j_sd) : NaN, jHi = n ? n.predicted_j + n.predicted_j_sd : NaN;
  const rows = [
    {key: 'j', label: 'J = zᵀz', values: runs.map((r) => r.measured.j), next: n && n.predicted_j, lo: jLo, hi: jHi},
    {key: 'v', label: 'V = √J', values: runs.map((r) => r.measured.v), next: n && Math.sqrt(Math.max(0, n.predicted_j)), lo: Math.sqrt(jLo), hi: Math.sqrt(jHi)},
  ];
  rows.forEach((row, k) => {
    const p = c.panel({top: c.m.t + k * (h + gap), height: h}).x(0.5, xEnd + 0.5);
    p.y(...extent(row.values.concat(n ? [row.lo, row.hi] : []), {withZero: true}));
    p.axisY(row.label);
    p.axisX({ticks, labels: k === 1});
    p.line(xs, row.values, 'loop-line');
    runs.forEach((r, i) => tip(p.dot(i + 1, row.values[i], 4.5, 'loop-point', {'data-run': r.id, ['data-' + row.key]: row.values[i]}),
                               `run ${runName(r, i)}: measured ${row.key.toUpperCase()} ${expo(row.values[i])}`));
    if (n) {
      p.band([xEnd - 0.18, xEnd + 0.18], [row.lo, row.lo], [row.hi, row.hi], 'loop-band');
      tip(p.dot(xEnd, row.next, 5, 'loop-next', {['data-' + row.key]: row.next, 'data-lo': row.lo, 'data-hi': row.hi}),
          `predicted next run: ${row.key.toUpperCase()} ${expo(row.next)} (±1σ: ${expo(row.lo)} to ${expo(row.hi)})`);
    }
  });
  c.xLabel(n ? 'run (the last: the predicted next run)' : 'run, in the order stored');
}

// ---------- simulated campaigns, strategies side by side ----------

const SIM_MODELS = {same: null, no_apparent_mass: {model: {apparent_mass: false}}, quasi_steady: {model: {aerodynamics: 'quasi_steady'}}};
const SIM_CLASSES = {fixed: 'sim-fixed', batch: 'sim-batch', rls: 'sim-rls', kalman: 'sim-kalman'};
let simResults = [];

async function waitJob(url, onProgress) {
  for (;;) {
    const j = await call('GET', url);
    if (['succeeded', 'failed', 'cancelled'].includes(j.state)) return j;
    onProgress(j.progress);
    await new Promise((ok) => setTimeout(ok, 250));
  }
}

async function simulate() {
  const strategies = [...document.querySelectorAll('#sim_strategies input:checked')].map((e) => e.value);
  if (!strategies.length) throw new FieldError($('sim_strategies'), 'Choose at least one strategy.');
  const noise = numberOf($('sim_noise')), camError = numberOf($('sim_cam_error')), seeds = numberOf($('sim_seeds'));
  const plant = {...current.case};
  const rig = {};
  if (noise !== undefined) rig.measurement_sd = noise;
  if (camError !== undefined) rig.cam_error_deg = camError;
  const base = {plant, rig, start: {strategy: $('sim_start').value}, seeds: {first: 1, count: seeds ?? 20}};
  const patch = SIM_MODELS[$('sim_controller_model').value];
  if (patch) base.controller_model = patch;
  const out = [];
  for (const [k, id] of strategies.entries()) {
    const body = {...base, controller: {identification: id, harmonics: current.harmonics}};
    const job = await call('POST', '/v1/campaign-simulations', body);
    const done = await waitJob(job.links.self, (f) => status($('sim_status'), `Simulating ${id} (${k + 1} of ${strategies.length}): ${Math.round(100 * f)} %`, 'busy'));
    if (done.state !== 'succeeded') throw new Error(`the ${id} simulation ${done.state}` + (done.error ? `: ${done.error.message}` : ''));
    out.push({id, result: done.result});
  }
  simResults = out;
  showSimulation();
  status($('sim_status'), `Simulated ${strategies.length} strateg${strategies.length === 1 ? 'y' : 'ies'} over ${seeds ?? 20} seeds each.`, 'ok');
}

function showSimulation() {
  $('sim_result').hidden = false;
  const body = $('sim_table').tBodies[0];
  body.textContent = '';
  const cams = (v) => (v === null || v === undefined ? '—' : String(v));
  for (const {id, result} of simResults) {
    const m = result.monte_carlo, t = result.campaign.totals;
    const tr = el('tr', {dataset: {strategy: id}});
    cell(tr, IDENTIFICATION_NAME[id]).dataset.label = 'strategy';
    cell(tr, m ? `${cams(m.median_cams['50'])}, ${cams(m.p90_cams['50'])}` : cams(t.cams_to_v_reduction['50'])).dataset.label = 'cams to 50 %';
    cell(tr, m ? `${cams(m.median_cams['90'])}, ${cams(m.p90_cams['90'])}` : cams(t.cams_to_v_reduction['90'])).dataset.label = 'cams to 90 %';
    cell(tr, m ? `${m.reached['90']} of ${m.finished}` : (t.cams_to_v_reduction['90'] === null ? 'no' : 'yes')).dataset.label = 'reached 90 %';
    cell(tr, m ? String(m.median_cams_printed) : String(t.cams)).dataset.label = 'cams printed';
    cell(tr, `${(100 * (m ? m.median_reduction_v_final : t.reduction_v_final)).toFixed(1)} %`).dataset.label = 'final V reduction';
    body.appendChild(tr);
  }
  draw($('sim_plot'), drawSimulationPlot);
}

function drawSimulationPlot(host) {
  const legend = simResults.map(({id}) => [id, SIM_CLASSES[id] + ' key', 'line']);
  const c = new Chart(host, {title: 'True V per run of the first seed, per strategy', className: 'sim', height: 280, margin: {l: 66, b: 44}, legend});
  const all = simResults.flatMap(({result}) => result.campaign.runs.map((r) => r.v_true));
  const longest = Math.max(1, ...simResults.map(({result}) => result.campaign.runs.length - 1));
  const p = c.panel().x(0, longest, {nice: false}).y(...extent(all, {withZero: true}));
  p.axisY('V = √J (true)');
  p.axisX({ticks: Array.from({length: longest + 1}, (_, i) => i).filter((t) => longest <= 12 || t % Math.ceil(longest / 10) === 0)});
  for (const {id, result} of simResults) {
    const vs = result.campaign.runs.map((r) => r.v_true);
    tip(p.line(vs.map((_, i) => i), vs, SIM_CLASSES[id], {'data-strategy': id, 'data-count': vs.length}),
        `${id}: ${result.campaign.totals.cams} cams, final V reduction ${(100 * result.campaign.totals.reduction_v_final).toFixed(1)} %`);
  }
  c.xLabel('run (0: the baseline; then the cams)');
}

// ---------- tare records ----------

const TARE_HEADER = ['time', 'fx', 'fy', 'mz'];
const TARE_NAME = {before: 'Tare before', after: 'Tare after'};

// A tare file's CSV text and a line about it; throws (on its field) naming the file when its header lacks
// a column (the service checks the samples and points at /reduction/tare_before/... for the rest).
async function readTareFile(which) {
  const input = $(`tare_${which}_file`);
  const file = input.files[0];
  if (!file) return null;
  const text = await file.text();
  const what = `${TARE_NAME[which]} (${file.name})`;
  const {header, headerLine, headerText, rows} = parseCsv(text);
  if (!header) throw new FieldError(input, `${what}: empty file (expected a header line time,fx,fy,mz and rows)`);
  const missing = missingColumns(header, TARE_HEADER);
  if (missing.length) throw new FieldError(input, `${what}, line ${headerLine}: the header line "${headerText}" lacks ${missing.join(', ')} (expected time,fx,fy,mz)`);
  if (!rows.length) throw new FieldError(input, `${what}: no samples after the header line`);
  const time = header.indexOf('time');
  const t0 = csvNumber(rows[0].fields[time]), t1 = csvNumber(rows[rows.length - 1].fields[time]);
  return {text, info: `${rows.length} sample${rows.length === 1 ? '' : 's'}, time ${sig(t0)} – ${sig(t1)} ${$('unit_time').value}`};
}

async function describeTareFile(which) {
  const info = $(`tare_${which}_info`);
  info.classList.remove('bad');
  setError($(`tare_${which}_file`), '');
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
    const m = part.match(/^(\S+)\s*:\s*(\S+)\s*,\s*(\S+)$/);
    const n = m ? csvNumber(m[1]) : NaN, s = m ? csvNumber(m[2]) : NaN, c = m ? csvNumber(m[3]) : NaN;
    if (!m || !Number.isInteger(n) || !Number.isFinite(s) || !Number.isFinite(c))
      throw new FieldError($('run_hhc'), `“${part}” is not “harmonic: sine, cosine” (e.g. 3: 2, 0; degrees)`);
    return {harmonic: n, sine_deg: s, cosine_deg: c};
  });
}

const runSource = () => document.querySelector('input[name=run_source]:checked').value;

function showRunSource() {
  const typedZ = runSource() === 'z';
  $('run_z_field').hidden = !typedZ;
  $('run_record_fields').hidden = typedZ;
  refreshButtons();
}

// z as typed: numbers separated by commas, spaces or new lines (the service checks its length and labels).
function parseZ(text) {
  const parts = text.split(/[\s,;]+/).filter(Boolean);
  if (!parts.length) throw new FieldError($('run_z'), 'type the measured z: numbers separated by commas or spaces');
  return parts.map((t, i) => {
    const v = csvNumber(t);
    if (!Number.isFinite(v)) throw new FieldError($('run_z'), `entry ${i + 1}, “${t}”, is not a number`);
    return v;
  });
}

async function addRun() {
  if (!current) return;
  if (runSource() === 'z') {
    const body = {kind: $('run_kind').value, hhc: parseHhc($('run_hhc').value), vibration: {z: parseZ($('run_z').value)}};
    const cam = $('run_cam').value.trim();
    if (cam) body.cam_id = cam;
    const run = await call('POST', current.links.runs, body);
    for (const id of ['run_z', 'run_cam']) $(id).value = '';
    await show(current.id);
    await loadList(true);
    status($('run_status'), `Run ${run.kind} added from the typed z (${current.runs.length} runs): J measured ${expo(run.measured.j)}, model ${expo(run.model.j)}.`, 'ok');
    return;
  }
  const file = $('run_file').files[0];
  if (!file) throw new FieldError($('run_file'), 'choose a record file (CSV) first');
  const units = {time: $('unit_time').value, force: $('unit_force').value, torque: $('unit_torque').value};
  const body = {
    kind: $('run_kind').value,
    hhc: parseHhc($('run_hhc').value),
    reduction: {record: {units, csv: await file.text()}},
  };
  const air = typedAir($('run_air_pressure'), $('run_air_temperature'));
  if (air) body.reduction.air = air;
  for (const which of ['before', 'after']) {
    const tare = await readTareFile(which);  // a tare record has no pulse or angle: units and samples only
    if (tare) body.reduction['tare_' + which] = {units: {...units}, csv: tare.text};
  }
  const cam = $('run_cam').value.trim();
  if (cam) body.cam_id = cam;
  const calibration = $('run_calibration').value;
  if (calibration) body.reduction.calibration = calibration;
  const run = await call('POST', current.links.runs, body);
  const warned = (run.warnings || []).map((w) => w.message).join(' ');
  // Each run states its own record, tares and cam: none carries over to the next run by accident.
  for (const id of ['run_file', 'tare_before_file', 'tare_after_file', 'run_cam']) $(id).value = '';
  for (const id of ['tare_before_info', 'tare_after_info']) $(id).textContent = '';
  await show(current.id);
  await loadList(true);
  status($('run_status'), `Run ${run.kind} added (${current.runs.length} runs): J measured ${expo(run.measured.j)}, model ${expo(run.model.j)}.` +
    (warned ? ` Warning: ${warned}` : ''), warned ? 'warn' : 'ok');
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
    // Removed already (another page, another user): show what is stored now, then say so (in the banner:
    // the run's details, where the button was, are gone).
    if (e.problem && e.problem.status === 404 && current && current.id === campaignId) {
      await show(campaignId).catch(() => {});
      updateListCount(current);
      banner(`${e.message} The runs shown are those stored now.`);
      return;
    }
    throw e;
  }
  ++detailSeq;  // a run detail still on its way is for the run just removed
  selectedRun = null;
  runDetail = null;
  $('run_detail').hidden = true;
  await show(campaignId);
  updateListCount(current);
  status($('run_status'), `Deleted ${what}.`, 'ok');
}

async function init() {
  useTokenField($('token'));
  connect({campaign: () => current, orders: vibrationOrders, guarded, changed: refreshButtons});
  const on = (id, ev, fn) => $(id).addEventListener(ev, fn);
  const opts = (where, fields, ...buttons) => ({where: $(where), fields: fields && $(fields), buttons: buttons.map($)});
  on('add_run', 'click', () => action(addRun, opts('run_status', 'add_run_box', 'add_run')));
  on('run_delete', 'click', () => action(deleteRun, opts('delete_status', null, 'run_delete', 'add_run')));
  for (const which of ['before', 'after']) on(`tare_${which}_file`, 'change', () => describeTareFile(which));
  on('unit_time', 'change', () => { for (const which of ['before', 'after']) describeTareFile(which); });
  on('run_file', 'change', () => { setError($('run_file'), ''); refreshButtons(); });
  on('run_z', 'input', () => { setError($('run_z'), ''); refreshButtons(); });
  for (const r of document.querySelectorAll('input[name=run_source]')) r.addEventListener('change', showRunSource);
  on('more', 'click', () => guarded(() => loadList(false)));
  on('create', 'click', () => action(create, opts('create_status', 'new_box', 'create')));
  on('identify', 'click', () => action(() => identify(false), opts('ident_status', 'ident_box', 'identify', 'order_next')));
  on('order_next', 'click', () => action(() => identify(true), opts('ident_status', 'ident_box', 'identify', 'order_next')));
  on('order_perturbation', 'click', () => action(orderPerturbation, opts('pert_status', 'pert_box', 'order_perturbation')));
  on('order_confirmation', 'click', () => action(orderConfirmation, opts('conf_status', 'confirmation_box', 'order_confirmation')));
  on('loop_set', 'click', () => action(setController, opts('loop_status', 'loop_box', 'loop_set')));
  on('simulate', 'click', () => action(simulate, opts('sim_status', 'sim_box', 'simulate')));
  on('conf_harmonic', 'change', refreshConfirmation);
  for (const f of ['conf_phase', 'conf_amplitudes']) on(f, 'input', () => { refreshButtons(); refreshConfirmationSoon(); });
  on('z_run', 'change', () => { if (current) draw($('z_plot'), drawZPlot); });
  on('harm_channel', 'change', drawHarmonics);
  on('token', 'change', () => guarded(async () => { await loadList(true); await loadCalibrations(); }));
  on('cal_create', 'click', () => action(createCalibration, opts('cal_status', 'cal_new_box', 'cal_create')));
  on('cal_close', 'click', closeCalibration);
  on('cal_axis', 'change', drawCalibrationTable);
  for (const id of ['new_name', 'cal_name']) on(id, 'input', refreshButtons);
  for (const axis of AXES) on('cal_file_' + axis, 'change', () => describeCalibrationFile(axis));
  // A number typed is checked at once against the contract's range, beside its field.
  for (const box of ['new_box', 'add_run_box', 'pert_box', 'ident_box', 'confirmation_box', 'loop_box', 'sim_box']) {
    $(box).addEventListener('input', (ev) => {
      if (!ev.target.matches('input[data-pointer][data-type]')) return;
      const r = readField(ev.target, {what: ev.target.dataset.kind === 'list' ? (ev.target.id === 'new_harmonics' ? 'harmonic' : 'amplitude') : 'value'});
      setError(ev.target, r.error || '');
    });
  }
  exportButtons($('runs_head'), {csv: $('runs'), name: 'runs'});
  exportButtons($('z_head'), {svg: $('z_plot'), name: 'z-per-component'});
  exportButtons($('components_head'), {csv: $('components'), name: 'z-components'});
  exportButtons($('bars_head'), {svg: $('bars'), name: '4-rev-measured-vs-model'});
  exportButtons($('phase_head'), {svg: $('phase_plot'), name: 'phase-average'});
  exportButtons($('harmonics_head'), {csv: $('harmonics'), name: 'harmonics'});
  exportButtons($('corrected_head'), {csv: $('corrected'), name: 'harmonics-corrected'});
  exportButtons($('matrix_head'), {csv: $('matrix'), name: 'sensitivity-matrix'});
  exportButtons($('predicted_head'), {svg: $('predicted_plot'), csv: $('predicted'), name: 'single-step-z'});
  exportButtons($('conf_head'), {svg: $('conf_plot'), name: 'confirmation-j-vs-amplitude'});
  exportButtons($('loop_plot_head'), {svg: $('loop_plot'), name: 'convergence'});
  exportButtons($('sim_head'), {svg: $('sim_plot'), csv: $('sim_table'), name: 'simulated-campaigns'});
  exportButtons($('cal_plot_head'), {svg: $('cal_plot'), name: 'calibration-bode'});
  exportButtons($('cal_table_exports'), {csv: $('cal_table'), name: 'calibration-table'});
  refreshButtons();
  try {
    await bindLimits(document.body);
    contract = await loadContract();
  } catch (e) {
    banner(`The service's field limits did not load (${e.message}); the service checks every value itself.`);
  }
  document.body.dataset.ready = 'true';
  guarded(async () => {
    await loadList(true);
    await loadCalibrations();
    const hash = location.hash.slice(1);
    if (/^[0-9A-Z]{26}$/.test(hash)) await show(hash);
  });
}

init();
