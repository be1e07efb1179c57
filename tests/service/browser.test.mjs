// The two pages in real Chromium (Debian's /usr/bin/chromium, driven by playwright-core): order an HHC cam end
// to end, with the HHC inputs found by an optimisation; the campaign page's runs, identification, cams and
// calibrations; and, each at 1280 px and at 390 px wide, the defects of issue 11 (typed text, defaults, stale
// cam links, the optimiser's report, the checks, errors beside their fields, no horizontal scroll, ticks,
// the groove preview, past cams and their labels, the campaign case, buttons, labels, favicon) and the comparison, exports and
// 3D view; the campaign's ordered cams after a reload, a typed z as a run and the air inputs; the closed-loop
// controller's convergence chart and simulated campaigns side by side. Expected values come from the contract file (api/openapi.yaml read by the yaml package), from the
// service's own documents fetched by the test, or from definitions (the HHC part of a schedule without HHC is 0).
import {test, before, after} from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {chromium} from 'playwright-core';
import {startService, tempDir, request, contract, SOURCE} from './lib/harness.mjs';
import {sig} from '../../service/web/lib/format.js';

const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
let svc, browser;

// The campaign tests' shared pieces: a POST that must succeed, and the default case.
const post = async (url, body) => {
  const r = await request(svc.base, 'POST', url, {body});
  assert.ok(r.status < 300, r.text);
  return r.json;
};
const CASE = {operating_point: {rpm: 600, pitch: {amplitude_deg: 40}}};

before(async () => {
  svc = await startService();
  browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    // playwright gives every launch a fresh, empty --user-data-dir of its own.
  });
});
after(async () => {
  await browser?.close();
  await svc?.stop();
});

async function svgHasContent(page, selector) {
  return page.$eval(selector, (host) => {
    const svg = host.querySelector('svg');
    return svg ? svg.querySelectorAll('rect, polyline, path, polygon, circle, line').length : 0;
  });
}

test('order an HHC cam from the form, optimised inputs, plots, downloads', async () => {
  const context = await browser.newContext({acceptDownloads: true});
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(svc.base + '/');
  await page.fill('#rpm', '600');
  await page.fill('#amplitude_deg', '40');

  // Client-side validation: a bad value is marked next to its field and nothing is sent.
  await page.waitForSelector('body[data-ready=true]');
  await page.fill('#rpm', '-3');
  await page.click('#predict');
  await page.waitForSelector('#rpm.invalid');
  assert.match(await page.textContent('#rpm + .msg'), /more than 0 and at most 20000; you gave -3/);
  await page.fill('#rpm', '600');

  // A server error lands next to the field its pointer names.
  await page.fill('#amplitude_deg', '80');
  await page.click('#predict');
  await page.waitForSelector('#amplitude_deg.invalid', {timeout: 20000});
  assert.match(await page.textContent('#amplitude_deg + .msg'), /amplitude/);
  await page.fill('#amplitude_deg', '40');

  // HHC inputs by an optimisation (single step on n = 3), then the prediction follows.
  await page.check('input[name=hhc_mode][value=optimise]');
  await page.selectOption('#opt_method', 'single_step');
  await page.fill('#opt_harmonics', '3');
  await page.click('#optimise');
  await page.waitForSelector('#progress:not([hidden])', {timeout: 5000}).catch(() => {});
  await page.waitForFunction(() => !document.querySelector('#order').disabled, null, {timeout: 60000});
  assert.equal(await page.$$eval('#hhc_table tbody tr', (rows) => rows.length), 1);

  assert.ok(await svgHasContent(page, '#bars') > 10, 'harmonic bars drawn');
  assert.ok(await svgHasContent(page, '#pitch_plot') >= 2, 'pitch schedule drawn');
  assert.ok(await svgHasContent(page, '#groove') > 0, 'groove preview shown');
  assert.match(await page.textContent('#summary'), /thrust/);

  await page.click('#order');
  await page.waitForSelector('#ordered[data-cam]', {timeout: 60000});
  const id = (await page.textContent('#ordered_id')).match(/[0-9A-Z]{26}/)[0];
  assert.equal(await page.getAttribute('#ordered', 'data-cam'), id);
  await page.waitForSelector(`#cam_list tr[data-id="${id}"]`);

  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#dl_stl')]);
  const file = await download.path();
  const bytes = fs.readFileSync(file);
  const triangles = bytes.readUInt32LE(80);
  assert.ok(triangles > 100);
  assert.equal(bytes.length, 84 + 50 * triangles, 'binary STL size');
  assert.match(download.suggestedFilename(), /\.stl$/);
  const dxf = await page.evaluate(async (u) => (await fetch(u)).text(), `/v1/cams/${id}/cam.dxf`);
  assert.match(dxf, /SECTION/);
  assert.deepEqual(errors, []);
  await page.screenshot({path: tempDir('cyclo-shot-') + '/form.png', fullPage: true});
  await context.close();
});

test('the vortex model from the form: two jobs with a progress bar, its time history and a flow picture', async () => {
  const context = await browser.newContext();
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  const jobs = [];
  page.on('request', (r) => {
    if (r.method() === 'POST' && r.url().endsWith('/v1/performance')) jobs.push(r.headers().prefer || '');
  });
  await page.goto(svc.base + '/');
  await page.waitForSelector('body[data-ready=true]');
  await page.fill('#amplitude_deg', '30');
  await page.selectOption('#aero_model', 'vortex');
  await page.waitForSelector('#vx_steps:visible');
  assert.equal(await page.isVisible('#aerofoil'), false, 'the vortex model reads no aerofoil table');
  // A small march: 60 steps (6 deg; 360 is a multiple), 6 revolutions.
  await page.fill('#vx_steps', '60');
  await page.fill('#vx_min_revs', '6');
  await page.fill('#vx_max_revs', '6');
  await page.click('#predict');
  await page.waitForSelector('#job_progress:not([hidden])', {timeout: 20000}).catch(() => {});
  await page.waitForSelector('#vortex_box:not([hidden])', {timeout: 180000});
  assert.deepEqual(jobs, ['respond-async', 'respond-async'], 'the baseline and the HHC case, each as a job');
  assert.equal(await page.isHidden('#job_progress'), true, 'the bar goes once the jobs are done');
  assert.ok(await svgHasContent(page, '#vortex_plot') > 0, 'the effective angle and LESP against azimuth');
  assert.match(await page.textContent('#vortex_note'), /6 revolutions marched/);
  // The first frame of the flow, then another one from the slider.
  await page.waitForSelector('#flow_img[data-frame="0"]', {timeout: 20000});
  const size = await page.$eval('#flow_img', (img) => img.decode().then(() => img.naturalWidth));
  assert.ok(size > 100, `the flow picture is drawn (${size} px wide)`);
  await page.$eval('#flow_frame', (e) => { e.value = '3'; e.dispatchEvent(new Event('input', {bubbles: true})); });
  await page.waitForSelector('#flow_img[data-frame="3"]', {timeout: 20000});
  assert.match(await page.textContent('#flow_frame_at'), /4 of 8/);
  assert.ok(await svgHasContent(page, '#pitch_plot') > 0);
  assert.deepEqual(errors, []);
  await context.close();
});

// A synthetic force-sensor record: 600 RPM, 4/Rev side force, once-per-revolution pulse, 2 kHz for 1 s.
function recordCsv() {
  const rows = ['time,fx,fy,mz,pulse'];
  for (let i = 0; i < 2000; ++i) {
    const t = i / 2000, psi = 2 * Math.PI * 10 * t;
    rows.push(`${t},${-0.1 - 0.05 * Math.cos(4 * psi)},${0.56 - 0.06 * Math.sin(4 * psi)},0.047,${(psi % (2 * Math.PI)) < 0.2 ? 1 : 0}`);
  }
  return rows.join('\n') + '\n';
}

async function checkStl(bytes) {
  const triangles = bytes.readUInt32LE(80);
  assert.ok(triangles > 100);
  assert.equal(bytes.length, 84 + 50 * triangles, 'binary STL size');
}

test('the campaign page lists a campaign, shows its runs and matrices, and orders the next cam', async () => {
  const c = await post('/v1/campaigns', {name: 'browser campaign', case: CASE});
  let labels;
  for (const [kind, hhc] of [['baseline', []], ['perturbation', [{harmonic: 3, sine_deg: 3}]], ['perturbation', [{harmonic: 3, cosine_deg: 3}]]]) {
    const vib = (await post('/v1/performance', {...CASE, hhc})).vibration;
    labels = vib.labels;
    await post(`/v1/campaigns/${c.id}/runs`, {kind, hhc, vibration: {z: vib.z}});
  }
  const context = await browser.newContext({acceptDownloads: true});
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(svc.base + '/campaigns');
  await page.waitForSelector(`#campaign_list tr[data-id="${c.id}"]`);
  await page.click(`#campaign_list tr[data-id="${c.id}"] a`);
  await page.waitForSelector('#detail:not([hidden])');
  assert.equal(await page.$$eval('#runs tbody tr', (rows) => rows.length), 3);
  assert.ok(await svgHasContent(page, '#bars') >= 6, 'measured vs model bars drawn');

  // Every z entry, measured and model, for every run: one row per label, a label cell plus two per run.
  const componentCells = () => page.$$eval('#components tbody tr', (rows) => rows.map((r) => r.cells.length));
  assert.deepEqual(await page.$$eval('#components tbody tr', (rows) => rows.map((r) => r.dataset.label)), labels);
  assert.deepEqual(await componentCells(), labels.map(() => 1 + 2 * 3));
  assert.match(await page.textContent('#components thead'), /1 baseline/);
  assert.ok(await svgHasContent(page, '#z_plot') >= 2 * labels.length, 'per-component bars drawn');

  // Perturbation cams: sine and cosine per amplitude, each with its files.
  assert.deepEqual(await page.$$eval('#pert_harmonic option', (o) => o.map((x) => x.value)), ['3']);
  await page.fill('#pert_amplitudes', '2, 4');
  await page.click('#order_perturbation');
  await page.waitForSelector('#perturbation_items:not([hidden])', {timeout: 120000});
  const items = await page.$$eval('#perturbation_items tbody tr', (rows) => rows.map((r) => ({
    cam: r.dataset.cam, component: r.cells[0].textContent, stl: r.querySelector('a.stl')?.getAttribute('href'),
  })));
  assert.equal(items.length, 2 * 2);
  assert.deepEqual(items.map((i) => i.component), ['sine', 'cosine', 'sine', 'cosine']);
  for (const i of items) assert.equal(i.stl, `/v1/cams/${i.cam}/cam.stl`);
  const [download] = await Promise.all([page.waitForEvent('download'),
    page.click(`#perturbation_items tbody tr:nth-child(2) a.stl`)]);
  await checkStl(fs.readFileSync(await download.path()));
  assert.match(download.suggestedFilename(), /\.stl$/);
  for (const i of items.slice(2)) {
    const r = await request(svc.base, 'GET', i.stl);
    assert.equal(r.status, 200);
    await checkStl(r.bytes);
  }
  // "Use for the next run" fills the add-run form with the cam's inputs.
  await page.click('#perturbation_items tbody tr:nth-child(1) button.use');
  assert.equal(await page.inputValue('#run_hhc'), '3: 2, 0');
  assert.equal(await page.inputValue('#run_cam'), items[0].cam);
  assert.equal(await page.inputValue('#run_kind'), 'perturbation');
  assert.ok(await page.$eval('#add_run_box', (d) => d.open));

  // A run from a CSV record, reduced by the service (kept out of the identification as kind other).
  await page.selectOption('#run_kind', 'other');
  await page.fill('#run_hhc', '');
  await page.setInputFiles('#run_file', {name: 'run.csv', mimeType: 'text/csv', buffer: Buffer.from(recordCsv())});
  await page.click('#add_run');
  await page.waitForFunction(() => document.querySelectorAll('#runs tbody tr').length === 4, null, {timeout: 20000});
  assert.match(await page.textContent('#runs tbody tr:last-child'), /other \(record\)/);
  assert.deepEqual(await componentCells(), labels.map(() => 1 + 2 * 4));

  // Its details: the phase average, the reduction figures and the harmonics with their half-widths.
  await page.click('#runs tbody tr:last-child');
  await page.waitForSelector('#run_reduction:not([hidden])', {timeout: 20000});
  assert.ok(await page.$eval('#runs tbody tr:last-child', (tr) => tr.classList.contains('selected')));
  assert.ok(await svgHasContent(page, '#phase_plot') > 0, 'phase average drawn');
  assert.equal(await page.$$eval('#phase_plot polyline', (p) => p.length), 2, 'Fx and Fy traces');
  assert.equal(await page.$$eval('#phase_plot polygon', (p) => p.length), 2, 'Fx and Fy scatter bands');
  const summary = await page.textContent('#reduction_summary');
  assert.match(summary, /revolutions\s*8/);
  assert.match(summary, /600\.00 ± 0\.00 RPM/);
  assert.match(summary, /tare drift/);
  const harmonics = await page.$$eval('#harmonics tbody tr', (rows) => rows.map((r) => [...r.cells].map((c) => c.textContent)));
  assert.equal(harmonics.length, 16);
  assert.equal(harmonics[3][0], '4');
  const figure = (text) => { const m = text.match(/^(\S+) ± (\S+)$/); assert.ok(m, text); return [Number(m[1]), Number(m[2])]; };
  const [fxCos, fxCosCi] = figure(harmonics[3][3]);
  assert.ok(Math.abs(fxCos + 0.05) < 1e-3 && fxCosCi >= 0, 'Fx 4/Rev cosine with its 95 % half-width');
  assert.equal(await page.$$eval('#harmonics tbody tr.vib', (r) => r.length), 4, '4, 8, 12, 16/Rev enter z');
  await page.selectOption('#harm_channel', 'fy');
  const fySine = await page.$eval('#harmonics tbody tr:nth-child(4)', (r) => r.cells[2].textContent);
  assert.ok(Math.abs(figure(fySine)[0] + 0.06) < 1e-3, fySine);
  assert.equal(await page.isHidden('#corrected_box'), true, 'no calibration, no corrected amplitudes');
  assert.equal(await page.isHidden('#run_cam_links'), false);
  assert.equal(await page.getAttribute('#run_cam_preview', 'href'), `/v1/cams/${items[0].cam}/preview.svg`);
  assert.equal(await page.getAttribute('#run_cam_stl', 'href'), `/v1/cams/${items[0].cam}/cam.stl`);
  const preview = await page.evaluate(async (u) => (await fetch(u)).text(), `/v1/cams/${items[0].cam}/preview.svg`);
  assert.match(preview, /<svg/);

  // A run posted as a vector has no record to show.
  await page.click('#runs tbody tr:first-child');
  await page.waitForSelector('#run_no_record:not([hidden])');
  assert.equal(await page.isHidden('#run_reduction'), true);
  assert.match(await page.textContent('#run_title'), /1 baseline/);

  // The buttons hold while the request is out.
  assert.ok(await page.evaluate(() => {
    const b = (id) => document.getElementById(id);
    b('identify').click();
    return b('identify').disabled && b('order_next').disabled;
  }));
  await page.waitForSelector('#identification:not([hidden])');
  await page.waitForFunction(() => !document.querySelector('#identify').disabled);
  assert.match(await page.textContent('#matrix'), /3s identified/);
  assert.match(await page.textContent('#matrix'), /3c model/);
  // The predicted z after the single step next to the baseline, one row per entry.
  const predicted = await page.$$eval('#predicted tbody tr', (rows) => rows.map((r) => [...r.cells].map((c) => c.textContent)));
  assert.equal(predicted.length, labels.length);
  assert.deepEqual(predicted.map((r) => r[0]), labels);
  for (const r of predicted) assert.ok(r.slice(1).every((v) => Number.isFinite(Number(v))), r.join(' '));
  assert.match(await page.textContent('#predicted thead'), /baseline.*predicted/);
  assert.ok(await svgHasContent(page, '#predicted_plot') >= 2 * labels.length);
  assert.match(await page.textContent('#fit'), /rank 2 of 2 inputs/);
  assert.match(await page.textContent('#fit'), /condition number 1\.00/);
  assert.equal(await page.isHidden('#ident_warning'), true, 'model-made runs fit: no warning');
  // The blade's mass moment the runs give, beside the case's, and which model the comparisons used.
  assert.match(await page.textContent('#mass_moment'), /^Blade mass moment m x_g from \d runs: .* kg m \(95 %, sd .*\) · the case's 2\.22\de-4 kg m .*; the comparisons use the case's blade\.$/);
  await page.click('#order_next');
  await page.waitForSelector('#next_cam:not([hidden])', {timeout: 60000});
  assert.match(await page.textContent('#next_cam_id'), /[0-9A-Z]{26}/);
  assert.equal(await page.textContent('#banner'), '');
  assert.deepEqual(errors, []);
  await page.screenshot({path: tempDir('cyclo-shot-') + '/campaign.png', fullPage: true});
  await context.close();
});

test('the campaign page flags near-resonance harmonics, a poor fit, and shows problems with their pointers', async () => {
  const c = await post('/v1/campaigns', {name: 'resonance campaign', case: CASE});
  // A single-degree-of-freedom rig, 180 Hz mode, 5 % damping: 16/Rev at 600 RPM (160 Hz) lies near it.
  const points = [];
  for (let f = 0; f <= 400; f += 2.5) {
    const r = f / 180, re = 1 - r * r, im = 0.1 * r, d = re * re + im * im;
    points.push({frequency_hz: f, magnitude: 1 / Math.sqrt(d), phase_deg: Math.atan2(-im, re) * 180 / Math.PI});
  }
  const run = await post(`/v1/campaigns/${c.id}/runs`, {
    kind: 'baseline', hhc: [],
    reduction: {record: {units: {time: 's', force: 'N', torque: 'N m'}, csv: recordCsv()}, calibration: {fx: {points}, fy: {points}}},
  });
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(svc.base + '/campaigns#' + c.id);
  await page.waitForSelector('#detail:not([hidden])');
  await page.click(`#runs tbody tr[data-id="${run.id}"]`);
  await page.waitForSelector('#corrected_box:not([hidden])', {timeout: 20000});
  const corrected = await page.$$eval('#corrected tbody tr', (rows) => rows.map((r) => ({
    n: Number(r.cells[0].textContent), flagged: r.classList.contains('resonance'), flag: r.cells[6].textContent,
  })));
  assert.equal(corrected.length, 16);
  assert.ok(corrected.find((r) => r.n === 16).flagged, '160 Hz is near the 180 Hz mode');
  assert.ok(!corrected.find((r) => r.n === 4).flagged);
  for (const r of corrected) assert.equal(r.flagged, /near resonance/.test(r.flag));
  await page.selectOption('#harm_channel', 'mz');
  assert.match(await page.textContent('#corrected'), /no transfer function for mz/);
  assert.match(await page.textContent('#reduction_summary'), /corrected harmonics/);

  // No perturbation runs yet: Identify cannot work and says why. Amplitudes out of the contract's range or
  // not numbers: the message stands beside the field, and nothing is ordered.
  assert.equal(await page.isDisabled('#identify'), true);
  assert.match(await page.textContent('#ident_why'), /1 baseline and 0 perturbation runs/);
  await page.fill('#pert_amplitudes', '2, 45');
  await page.click('#order_perturbation');
  await page.waitForFunction(() => /2 of 2: must be more than 0 and at most 30; you gave 45/.test(document.querySelector('#pert_amplitudes + .msg').textContent));
  await page.fill('#pert_amplitudes', '2, x');
  await page.click('#order_perturbation');
  await page.waitForFunction(() => /“x” is not a number/.test(document.querySelector('#pert_amplitudes + .msg').textContent));
  assert.equal(await page.isHidden('#perturbation_items'), true);

  // Two perturbations, one of them far off the linear model: a warning about the fit.
  for (const [hhc, scale] of [[[{harmonic: 3, sine_deg: 3}], 1], [[{harmonic: 3, cosine_deg: 3}], 5], [[{harmonic: 3, sine_deg: -3}], 1]]) {
    const z = (await post('/v1/performance', {...CASE, hhc})).vibration.z.map((v, i) => (i % 3 === 0 ? v * scale : v));
    await post(`/v1/campaigns/${c.id}/runs`, {kind: 'perturbation', hhc, vibration: {z}});
  }
  await page.reload();
  await page.waitForSelector('#detail:not([hidden])');
  await page.click('#identify');
  await page.waitForSelector('#identification:not([hidden])');
  await page.waitForSelector('#ident_warning:not([hidden])');
  assert.match(await page.textContent('#ident_warning'), /residual rms/);
  // A bearing outside the contract's range: the message stands beside the field, nothing is ordered.
  await page.fill('#bearing_od_mm', '0');
  await page.click('#order_next');
  await page.waitForFunction(() => /more than 0/.test(document.querySelector('#bearing_od_mm + .msg')?.textContent || ''));
  assert.equal(await page.textContent('#banner'), '');
  assert.deepEqual(errors, []);
  await page.close();
});

// Calibration tables as a rig researcher exports them: header line, one row per test frequency.
function calibrationCsv(points) {
  return 'frequency_hz,magnitude,phase_deg\n' + points.map((p) => `${p.frequency_hz},${p.magnitude},${p.phase_deg}`).join('\n') + '\n';
}
const smoothMag = (f) => 1 + 0.5 * (f / 200) ** 2;
function smoothTable() {  // 0..500 Hz every 10 Hz, no resonance
  const out = [];
  for (let f = 0; f <= 500; f += 10) out.push({frequency_hz: f, magnitude: smoothMag(f), phase_deg: -30 * f / 200});
  return out;
}
function resonantTable() {  // a single-degree-of-freedom mode at 180 Hz, 5 % damping, every 5 Hz to 500 Hz
  const out = [];
  for (let f = 0; f <= 500; f += 5) {
    const r = f / 180, re = 1 - r * r, im = 0.1 * r, d = re * re + im * im;
    out.push({frequency_hz: f, magnitude: 1 / Math.sqrt(d), phase_deg: Math.atan2(-im, re) * 180 / Math.PI});
  }
  return out;
}

test('the campaign page stores calibrations from CSV tables, plots them, and corrects runs with them', async () => {
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(svc.base + '/campaigns');
  await page.waitForSelector('#cal_list');
  const csvFile = (name, points) => ({name, mimeType: 'text/csv', buffer: Buffer.from(calibrationCsv(points))});
  const listRow = (name) => page.$eval(`#cal_list tr[data-name="${name}"]`, (tr) => [...tr.cells].map((c) => c.textContent));
  const bannerText = () => page.textContent('#banner');

  // A smooth table for Fx and Fy, read in the browser, stored, listed and plotted.
  await page.click('#cal_new_box summary');
  await page.fill('#cal_name', 'rig-smooth');
  await page.fill('#cal_description', 'balance re-mounted; shaker test');
  await page.setInputFiles('#cal_file_fx', csvFile('fx.csv', smoothTable()));
  await page.setInputFiles('#cal_file_fy', csvFile('fy.csv', smoothTable()));
  await page.waitForFunction(() => /51 points, 0–500 Hz/.test(document.querySelector('#cal_info_fy').textContent));
  await page.click('#cal_create');
  await page.waitForSelector('#cal_list tr[data-name="rig-smooth"]', {timeout: 20000});
  await page.waitForSelector('#cal_detail:not([hidden])');
  assert.deepEqual((await listRow('rig-smooth')).slice(0, 4), ['rig-smooth', 'fx, fy', '0–500', '0']);
  assert.match(await page.textContent('#cal_title'), /rig-smooth/);
  assert.match(await page.textContent('#cal_description_text'), /shaker test/);
  assert.equal(await page.$$eval('#cal_plot polyline[data-axis]', (p) => p.length), 4, 'magnitude and phase for Fx and Fy');
  assert.equal(await page.$$eval('#cal_plot circle.resonance[data-axis]', (c) => c.length), 0, 'a smooth table: nothing near a resonance');
  assert.equal(await page.$$eval('#cal_table tbody tr', (r) => r.length), 51);
  const row = await page.$eval('#cal_table tbody tr:nth-child(21)', (r) => [...r.cells].map((c) => c.textContent));
  assert.equal(row[0], '200');
  assert.equal(Number(row[1]), 1.5);
  assert.equal(Number(row[3]), -30);
  assert.equal(await page.inputValue('#cal_name'), '', 'the form is cleared once stored');
  const stored = await request(svc.base, 'GET', '/v1/calibrations/rig-smooth');
  assert.equal(stored.status, 200);
  assert.equal(stored.json.description, 'balance re-mounted; shaker test');
  assert.deepEqual(stored.json.axes.fx.points.map((p) => p.magnitude), smoothTable().map((p) => p.magnitude));

  // A malformed line: the message beside the file names it and the line, and nothing is sent.
  const lines = calibrationCsv(smoothTable()).split('\n');
  lines[4] = '30,abc,-4.5';  // line 5 of the file
  await page.fill('#cal_name', 'rig-broken');
  await page.setInputFiles('#cal_file_fx', {name: 'broken.csv', mimeType: 'text/csv', buffer: Buffer.from(lines.join('\n'))});
  await page.setInputFiles('#cal_file_fy', []);
  await page.waitForSelector('#cal_info_fx.bad');
  await page.click('#cal_create');
  await page.waitForFunction(() => /broken\.csv\), line 5: magnitude "abc" is not a number/.test(document.querySelector('#cal_file_fx + .msg')?.textContent || ''));
  await page.setInputFiles('#cal_file_fx', {name: 'header.csv', mimeType: 'text/csv', buffer: Buffer.from('f,mag,phase\n0,1,0\n10,1,0\n')});
  await page.click('#cal_create');
  await page.waitForFunction(() => /line 1: the header line/.test(document.querySelector('#cal_file_fx + .msg').textContent));
  assert.equal((await request(svc.base, 'GET', '/v1/calibrations/rig-broken')).status, 404);

  // A name taken: the service's 409 beside the name (its pointer); the stored one is unchanged.
  const nameMsg = () => page.textContent('#cal_name + .msg');
  await page.fill('#cal_name', 'rig-smooth');
  await page.setInputFiles('#cal_file_fx', csvFile('fx.csv', resonantTable()));
  await page.click('#cal_create');
  await page.waitForFunction(() => /stored already/.test(document.querySelector('#cal_name + .msg')?.textContent || ''));
  assert.match(await nameMsg(), /'rig-smooth' is stored already/);
  assert.doesNotMatch(await nameMsg(), /\/name|Conflict/);
  assert.ok(await page.$eval('#cal_name', (e) => e.classList.contains('invalid')));
  assert.deepEqual((await request(svc.base, 'GET', '/v1/calibrations/rig-smooth')).json.axes, stored.json.axes);
  // A name the service refuses: 422 with its pointer.
  await page.fill('#cal_name', 'bad name');
  await page.click('#cal_create');
  await page.waitForFunction(() => /you gave "bad name"/.test(document.querySelector('#cal_name + .msg').textContent) &&
                                   !document.querySelector('#cal_create').disabled);
  assert.match(await nameMsg(), /^Expected 1 to 64 of A-Z a-z 0-9/);

  // One with a resonance on Fy: flagged in the list, circled in the plot, flagged rows in the table.
  await page.fill('#cal_name', 'rig-resonant');
  await page.setInputFiles('#cal_file_fx', csvFile('fx.csv', smoothTable()));
  await page.setInputFiles('#cal_file_fy', csvFile('fy-mode.csv', resonantTable()));
  await page.click('#cal_create');
  await page.waitForSelector('#cal_list tr[data-name="rig-resonant"]', {timeout: 20000});
  assert.equal(await bannerText(), '');
  const flags = Number((await listRow('rig-resonant'))[3]);
  assert.ok(flags > 0, 'resonance flags counted');
  await page.waitForFunction(() => /rig-resonant/.test(document.querySelector('#cal_title').textContent));
  assert.equal(await page.$$eval('#cal_plot circle.resonance[data-axis="fy"]', (c) => c.length), 2 * flags, 'on both panels');
  assert.equal(await page.$$eval('#cal_plot circle.resonance[data-axis="fx"]', (c) => c.length), 0);
  await page.selectOption('#cal_axis', 'fy');
  assert.equal(await page.$$eval('#cal_table tbody tr.resonance', (r) => r.length), flags);
  assert.equal(await page.$$eval('#cal_table tbody tr', (r) => r.length), 101);
  // Back to the first from the list.
  await page.click('#cal_list tr[data-name="rig-smooth"] a');
  await page.waitForFunction(() => /rig-smooth/.test(document.querySelector('#cal_title').textContent));
  assert.equal(await page.$$eval('#cal_plot circle.resonance[data-axis]', (c) => c.length), 0);

  // A campaign with the smooth calibration as its default, created from the form.
  assert.deepEqual(await page.$$eval('#new_calibration option', (o) => o.map((x) => x.value)), ['', 'rig-resonant', 'rig-smooth']);
  await page.fill('#new_name', 'calibrated campaign');
  await page.selectOption('#new_calibration', 'rig-smooth');
  await page.click('#create');
  await page.waitForSelector('#detail:not([hidden])');
  await page.waitForFunction(() => /calibrated campaign/.test(document.querySelector('#campaign_title').textContent));
  assert.match(await page.textContent('#campaign_calibration'), /^Calibration rig-smooth/);
  const id = (await page.textContent('#campaign_case')).match(/^[0-9A-Z]{26}/)[0];
  assert.equal((await request(svc.base, 'GET', '/v1/campaigns/' + id)).json.calibration, 'rig-smooth');
  assert.deepEqual(await page.$$eval('#run_calibration option', (o) => o.map((x) => [x.value, x.textContent])),
                   [['', 'campaign default (rig-smooth)'], ['rig-resonant', 'rig-resonant'], ['rig-smooth', 'rig-smooth']]);

  // A run from a CSV record with the campaign default: corrected by |H| of rig-smooth.
  await page.click('#add_run_box summary');
  await page.selectOption('#run_kind', 'baseline');
  await page.fill('#run_hhc', '');
  await page.setInputFiles('#run_file', {name: 'run.csv', mimeType: 'text/csv', buffer: Buffer.from(recordCsv())});
  await page.click('#add_run');
  await page.waitForFunction(() => document.querySelectorAll('#runs tbody tr').length === 1, null, {timeout: 20000});
  await page.click('#runs tbody tr:nth-child(1)');
  await page.waitForSelector('#corrected_box:not([hidden])', {timeout: 20000});
  const summary = await page.textContent('#reduction_summary');
  assert.match(summary, /calibration\s*rig-smooth · corrects fx, fy/);
  assert.match(summary, /corrected harmonics/);
  const corrected = () => page.$$eval('#corrected tbody tr', (rows) => rows.map((r) => ({
    n: Number(r.cells[0].textContent), amplitude: Number(r.cells[2].textContent.split(' ± ')[0]),
    h: Number(r.cells[4].textContent), flagged: r.classList.contains('resonance'),
  })));
  let rows = await corrected();
  assert.equal(rows.length, 16);
  const fx4 = rows.find((r) => r.n === 4);
  assert.ok(Math.abs(fx4.h - smoothMag(40)) < 1e-3, `|H(40 Hz)| ${fx4.h}`);
  assert.ok(Math.abs(fx4.amplitude - 0.05 / smoothMag(40)) < 1e-3, `corrected Fx 4/Rev ${fx4.amplitude}`);
  assert.ok(rows.every((r) => !r.flagged));

  // A second run naming the resonant calibration itself: its Fy 16/Rev (160 Hz) is flagged.
  if (!(await page.$eval('#add_run_box', (d) => d.open))) await page.click('#add_run_box summary');
  await page.selectOption('#run_kind', 'other');
  await page.selectOption('#run_calibration', 'rig-resonant');
  await page.setInputFiles('#run_file', {name: 'run2.csv', mimeType: 'text/csv', buffer: Buffer.from(recordCsv())});
  await page.click('#add_run');
  await page.waitForFunction(() => document.querySelectorAll('#runs tbody tr').length === 2, null, {timeout: 20000});
  await page.click('#runs tbody tr:nth-child(2)');
  await page.waitForFunction(() => /rig-resonant/.test(document.querySelector('#reduction_summary').textContent), null, {timeout: 20000});
  await page.selectOption('#harm_channel', 'fy');
  rows = await corrected();
  assert.ok(rows.find((r) => r.n === 16).flagged, '160 Hz lies near the 180 Hz mode');
  assert.ok(!rows.find((r) => r.n === 4).flagged);
  const runs = (await request(svc.base, 'GET', '/v1/campaigns/' + id)).json.runs;
  const detail = async (r) => (await request(svc.base, 'GET', `/v1/campaigns/${id}/runs/${r.id}`)).json.reduction.calibration;
  assert.deepEqual(await detail(runs[0]), {name: 'rig-smooth', axes: ['fx', 'fy']});
  assert.deepEqual(await detail(runs[1]), {name: 'rig-resonant', axes: ['fx', 'fy']});

  // The campaign's harmonic frequencies are marked on the calibration's plot.
  await page.click('#campaign_calibration a');
  await page.waitForFunction(() => document.querySelectorAll('#cal_plot .harmonic-mark').length > 0);
  assert.equal(await bannerText(), '');
  assert.deepEqual(errors, []);
  await page.screenshot({path: tempDir('cyclo-shot-') + '/calibrations.png', fullPage: true});
  await page.close();
});

// Tare records as the rig writes them: header time,fx,fy,mz, constant offsets, 201 samples over 0.5 s
// starting at t0 (mean time t0 + 0.25 s).
function tareCsv(t0, fx, fy, mz) {
  const rows = ['time,fx,fy,mz'];
  for (let i = 0; i <= 200; ++i) rows.push(`${(t0 + 0.0025 * i).toFixed(4)},${fx},${fy},${mz}`);
  return rows.join('\n') + '\n';
}

test('the campaign page adds a run with tare records before and after, and deletes runs posted by mistake', async () => {
  const c = await post('/v1/campaigns', {name: 'tare campaign', case: CASE});
  const vib = (await post('/v1/performance', {...CASE, hhc: []})).vibration;
  const first = await post(`/v1/campaigns/${c.id}/runs`, {kind: 'baseline', hhc: [], vibration: {z: vib.z}});
  const second = await post(`/v1/campaigns/${c.id}/runs`, {kind: 'baseline', hhc: [], vibration: {z: vib.z}});

  // Tares before (mean time -0.75 s) and after (1.75 s) the record; the record's complete revolutions run
  // from 0.1 s to 0.9 s (mid 0.5 s), so the offsets interpolated to mid-record are the mean of the two.
  const TB = {t0: -1.0, fx: 0.02, fy: 0.01, mz: 0.002};
  const TA = {t0: 1.5, fx: 0.03, fy: 0.01, mz: 0.001};
  const tareAt = (t, ch) => TB[ch] + (TA[ch] - TB[ch]) * (t - (TB.t0 + 0.25)) / ((TA.t0 + 0.25) - (TB.t0 + 0.25));
  // The record is the one of the other tests with the drifting offsets added to each channel.
  const rows = ['time,fx,fy,mz,pulse'];
  for (let i = 0; i < 2000; ++i) {
    const t = i / 2000, psi = 2 * Math.PI * 10 * t;
    rows.push(`${t},${-0.1 - 0.05 * Math.cos(4 * psi) + tareAt(t, 'fx')},${0.56 - 0.06 * Math.sin(4 * psi) + tareAt(t, 'fy')},` +
              `${0.047 + tareAt(t, 'mz')},${(psi % (2 * Math.PI)) < 0.2 ? 1 : 0}`);
  }
  const csv = (name, text) => ({name, mimeType: 'text/csv', buffer: Buffer.from(text)});

  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(svc.base + '/campaigns#' + c.id);
  await page.waitForSelector('#detail:not([hidden])');
  await page.waitForFunction(() => /tare campaign/.test(document.querySelector('#campaign_title').textContent));
  assert.equal(await page.$$eval('#runs tbody tr', (r) => r.length), 2);
  const listCount = () => page.textContent(`#campaign_list tr[data-id="${c.id}"] td:nth-child(3)`);
  assert.equal(await listCount(), '2');

  // A tare file without an mz column: the message beside it names the file and the line; nothing is posted.
  await page.click('#add_run_box summary');
  await page.selectOption('#run_kind', 'other');
  await page.fill('#run_hhc', '');
  await page.setInputFiles('#run_file', csv('run.csv', rows.join('\n') + '\n'));
  await page.setInputFiles('#tare_before_file', csv('bad-tare.csv', 'time,fx,fy\n0,0,0\n'));
  await page.waitForSelector('#tare_before_info.bad');
  await page.click('#add_run');
  await page.waitForFunction(() => /bad-tare\.csv\), line 1: .*lacks mz/.test(document.querySelector('#tare_before_file + .msg')?.textContent || ''));
  assert.equal((await request(svc.base, 'GET', '/v1/campaigns/' + c.id)).json.runs.length, 2, 'nothing posted');

  // The two tares: read in the browser, sent as reduction.tare_before / tare_after.
  await page.setInputFiles('#tare_before_file', csv('tare-before.csv', tareCsv(TB.t0, TB.fx, TB.fy, TB.mz)));
  await page.setInputFiles('#tare_after_file', csv('tare-after.csv', tareCsv(TA.t0, TA.fx, TA.fy, TA.mz)));
  await page.waitForFunction(() => /201 samples/.test(document.querySelector('#tare_after_info').textContent));
  assert.match(await page.textContent('#tare_before_info'), /201 samples, time -1 – -0\.5 s/);
  await page.click('#add_run');
  await page.waitForFunction(() => document.querySelectorAll('#runs tbody tr').length === 3, null, {timeout: 20000});
  assert.equal(await page.textContent('#banner'), '');
  assert.equal(await listCount(), '3');
  const stored = (await request(svc.base, 'GET', '/v1/campaigns/' + c.id)).json.runs;
  const tared = stored[2];
  assert.equal(tared.kind, 'other');
  assert.ok(tared.reduced);

  // Its details show the tare applied, the offsets at mid-record, and the drift after - before.
  await page.click(`#runs tbody tr[data-id="${tared.id}"]`);
  await page.waitForSelector('#run_reduction:not([hidden])', {timeout: 20000});
  const rowText = (key) => page.textContent(`#reduction_summary tr[data-row="${key}"] td`);
  const figure = (text, ch, unit) => {
    const m = text.match(new RegExp(`${ch} (\\S+) ${unit}`));
    assert.ok(m, `${ch} in "${text}"`);
    return Number(m[1]);
  };
  const TOL = 1e-4;  // the page shows 4 significant figures
  assert.ok(await page.$eval('#reduction_summary tr[data-row="tare"]', (tr) => tr.classList.contains('tare-applied')));
  const tare = await rowText('tare');
  assert.match(tare, /^applied: /);
  assert.ok(Math.abs(figure(tare, 'Fx', 'N') - 0.025) < TOL, `Fx tare offset at mid-record: ${tare}`);
  assert.ok(Math.abs(figure(tare, 'Fy', 'N') - 0.01) < TOL, tare);
  assert.ok(Math.abs(figure(tare, 'Mz', 'N m') - 0.0015) < TOL, tare);
  const drift = await rowText('tare-drift');
  assert.ok(Math.abs(figure(drift, 'Fx', 'N') - 0.01) < TOL, `Fx drift 0.03 - 0.02 N: ${drift}`);
  assert.ok(Math.abs(figure(drift, 'Fy', 'N')) < TOL, drift);
  assert.ok(Math.abs(figure(drift, 'Mz', 'N m') + 0.001) < TOL, drift);
  // The mean Fx is the record's -0.1 N with the offsets taken off (as measured it is -0.075 N on average).
  const summary = await page.textContent('#reduction_summary');
  const mean = summary.match(/mean\s*(Fx .*? N m)/);
  assert.ok(mean, summary);
  assert.ok(Math.abs(figure(mean[1], 'Fx', 'N') + 0.1) < 1e-3, `offset-corrected mean Fx: ${mean[1]}`);
  assert.ok(Math.abs(figure(mean[1], 'Fy', 'N') - 0.56) < 1e-3, mean[1]);
  assert.ok(Math.abs(figure(mean[1], 'Mz', 'N m') - 0.047) < 1e-3, mean[1]);
  const detail = (await request(svc.base, 'GET', `/v1/campaigns/${c.id}/runs/${tared.id}`)).json.reduction.tare;
  assert.equal(detail.applied, true);
  assert.ok(Math.abs(detail.drift_fx_n - 0.01) < 1e-9);

  // Nothing of that run carries over to the next: its record and tares are cleared from the form.
  for (const id of ['#run_file', '#tare_before_file', '#tare_after_file'])
    assert.equal(await page.$eval(id, (e) => e.files.length), 0, id);
  assert.equal(await page.textContent('#tare_before_info'), '');
  // A run without tares says so.
  await page.setInputFiles('#run_file', csv('run2.csv', recordCsv()));
  await page.click('#add_run');
  await page.waitForFunction(() => document.querySelectorAll('#runs tbody tr').length === 4, null, {timeout: 20000});
  await page.click('#runs tbody tr:last-child');
  await page.waitForFunction(() => /none applied/.test(document.querySelector('#reduction_summary')?.textContent), null, {timeout: 20000});
  assert.match(await rowText('tare-drift'), /no tare records/);

  // Deleting the second baseline: the confirm names the run; dismissed, nothing happens.
  const dialogs = [];
  await page.click(`#runs tbody tr[data-id="${second.id}"]`);
  await page.waitForSelector('#run_no_record:not([hidden])');
  page.once('dialog', (d) => { dialogs.push(d.message()); d.dismiss(); });
  await page.click('#run_delete');
  await page.waitForFunction(() => !document.querySelector('#run_delete').disabled);
  assert.equal(dialogs.length, 1);
  assert.match(dialogs[0], new RegExp(`run 2 baseline, id ${second.id}`));
  assert.equal(await page.$$eval('#runs tbody tr', (r) => r.length), 4);
  assert.equal((await request(svc.base, 'GET', '/v1/campaigns/' + c.id)).json.runs.length, 4);

  // Accepted: the row, its z columns and its details go; the stored campaign and the list's count follow.
  page.once('dialog', (d) => { dialogs.push(d.message()); d.accept(); });
  await page.click('#run_delete');
  await page.waitForFunction((id) => !document.querySelector(`#runs tbody tr[data-id="${id}"]`), second.id, {timeout: 20000});
  assert.equal(dialogs.length, 2);
  const after = (await request(svc.base, 'GET', '/v1/campaigns/' + c.id)).json;
  assert.equal(after.runs.length, 3);
  assert.ok(!after.runs.some((r) => r.id === second.id), 'GET no longer lists the run');
  assert.deepEqual(after.runs.slice(0, 2).map((r) => r.id), [first.id, tared.id]);
  assert.deepEqual(await page.$$eval('#runs tbody tr', (r) => r.map((tr) => tr.dataset.id)), after.runs.map((r) => r.id));
  assert.equal(await page.isHidden('#run_detail'), true);
  assert.deepEqual(await page.$$eval('#components tbody tr', (r) => [...new Set(r.map((tr) => tr.cells.length))]), [1 + 2 * 3]);
  assert.equal(await page.$$eval('#z_run option', (o) => o.length), 3);
  assert.equal(await listCount(), '3');
  assert.equal(await page.textContent('#banner'), '');
  assert.equal((await request(svc.base, 'GET', `/v1/campaigns/${c.id}/runs/${second.id}`)).status, 404);

  // A run removed elsewhere meanwhile: the 404 lands in the banner and the table shows what is stored.
  await page.click(`#runs tbody tr[data-id="${first.id}"]`);
  await page.waitForSelector('#run_no_record:not([hidden])');
  assert.equal((await request(svc.base, 'DELETE', `/v1/campaigns/${c.id}/runs/${first.id}`)).status, 204);
  page.once('dialog', (d) => d.accept());
  await page.click('#run_delete');
  await page.waitForSelector('#banner:not([hidden])');
  await page.waitForFunction((id) => !document.querySelector(`#runs tbody tr[data-id="${id}"]`), first.id);
  assert.equal(await page.$$eval('#runs tbody tr', (r) => r.length), 2);
  assert.equal(await listCount(), '2');
  assert.deepEqual(errors, []);
  await page.screenshot({path: tempDir('cyclo-shot-') + '/tare-delete.png', fullPage: true});
  await page.close();
});

test('the campaign page orders confirmation cams around the optimum and plots J against amplitude', async () => {
  const modelZ = async (hhc) => (await post('/v1/performance', {...CASE, hhc})).vibration.z;
  const c = await post('/v1/campaigns', {name: 'confirmation campaign', case: CASE});
  for (const [kind, hhc] of [['baseline', []], ['perturbation', [{harmonic: 3, sine_deg: 3}]], ['perturbation', [{harmonic: 3, cosine_deg: 3}]]])
    await post(`/v1/campaigns/${c.id}/runs`, {kind, hhc, vibration: {z: await modelZ(hhc)}});

  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(svc.base + '/campaigns#' + c.id);
  await page.waitForSelector('#detail:not([hidden])');
  await page.waitForFunction(() => /confirmation campaign/.test(document.querySelector('#campaign_title').textContent));
  assert.deepEqual(await page.$$eval('#conf_harmonic option', (o) => o.map((x) => x.value)), ['3']);
  const points = () => page.$$eval('#conf_plot circle.conf-point:not(.key)', (cs) => cs.map((c) => ({
    run: c.dataset.run, amplitude: Number(c.dataset.amplitude), j: Number(c.dataset.j),
  })));
  // Before an identification there is no phase: only the baseline, at amplitude 0, and no curve.
  await page.waitForSelector('#conf_plot svg');
  assert.deepEqual((await points()).map((p) => p.amplitude), [0]);
  assert.equal(await page.$$eval('#conf_plot polyline.conf-model', (p) => p.length), 0);

  // Identify through the page: the confirmation form takes the single step's phase and 0.5 ... 1.5 times its amplitude.
  await page.click('#identify');
  await page.waitForSelector('#identification:not([hidden])');
  const ident = await post(`/v1/campaigns/${c.id}/identification`, {});
  const [step] = ident.identification.single_step.inputs;
  assert.equal(step.harmonic, 3);
  assert.ok(step.amplitude_deg > 0.5 && 1.5 * step.amplitude_deg <= 30, `single step ${step.amplitude_deg} deg`);
  const amplitudes = [0.5, 0.75, 1, 1.25, 1.5].map((f) => Number((f * step.amplitude_deg).toFixed(2)));
  assert.equal(await page.inputValue('#conf_harmonic'), '3');
  assert.ok(Math.abs(Number(await page.inputValue('#conf_phase')) - step.phase_deg) < 1e-9, await page.inputValue('#conf_phase'));
  assert.deepEqual((await page.inputValue('#conf_amplitudes')).split(',').map(Number), amplitudes);
  assert.match(await page.textContent('#conf_source'), /single step/);
  // The single-step amplitude is marked, and the model curve runs to 1.6 times it.
  await page.waitForSelector('#conf_plot polyline.conf-model');
  assert.ok(Math.abs(Number(await page.getAttribute('#conf_plot line.conf-step', 'data-amplitude')) - step.amplitude_deg) < 1e-9);

  // Order the confirmation cams through the page; the button holds while the request is out.
  assert.ok(await page.evaluate(() => { const b = document.getElementById('order_confirmation'); b.click(); return b.disabled; }));
  await page.waitForSelector('#confirmation_items:not([hidden])', {timeout: 120000});
  await page.waitForFunction(() => !document.querySelector('#order_confirmation').disabled);
  assert.equal(await page.textContent('#banner'), '');
  const items = await page.$$eval('#confirmation_items tbody tr', (rows) => rows.map((r) => ({
    cam: r.dataset.cam, amplitude: Number(r.cells[0].textContent),
    stl: r.querySelector('a.stl')?.getAttribute('href'), preview: r.querySelector('a.preview')?.getAttribute('href'),
  })));
  assert.equal(items.length, 5);
  assert.deepEqual(items.map((i) => i.amplitude), amplitudes);
  for (const i of items) {
    assert.equal(i.stl, `/v1/cams/${i.cam}/cam.stl`);
    assert.equal(i.preview, `/v1/cams/${i.cam}/preview.svg`);
  }
  const stl = await request(svc.base, 'GET', items[2].stl);
  assert.equal(stl.status, 200);
  await checkStl(stl.bytes);

  // "Use for the next run": kind other, the item's inputs as sine, cosine, its cam.
  await page.click('#confirmation_items tbody tr:nth-child(4) button.use');
  assert.equal(await page.inputValue('#run_kind'), 'other');
  assert.equal(await page.inputValue('#run_cam'), items[3].cam);
  assert.ok(await page.$eval('#add_run_box', (d) => d.open));
  const m = (await page.inputValue('#run_hhc')).match(/^3: (\S+), (\S+)$/);
  assert.ok(m, await page.inputValue('#run_hhc'));
  const [sine, cosine] = [Number(m[1]), Number(m[2])];
  assert.ok(Math.abs(Math.hypot(sine, cosine) - amplitudes[3]) < 1e-6, `${sine}, ${cosine}`);
  // theta = A sin(n (psi + phase)): sine A cos(n phase), cosine A sin(n phase).
  assert.ok(Math.abs(sine - amplitudes[3] * Math.cos(3 * step.phase_deg * Math.PI / 180)) < 1e-6, `${sine}`);

  // Runs at three of the amplitudes (the model's z); the campaign shown afresh, identified again.
  const posted = [];
  for (const k of [0, 2, 4]) {
    const hhc = [{harmonic: 3, amplitude_deg: amplitudes[k], phase_deg: step.phase_deg}];
    const r = await post(`/v1/campaigns/${c.id}/runs`, {kind: 'other', hhc, cam_id: items[k].cam, vibration: {z: await modelZ(hhc)}});
    posted.push({id: r.id, amplitude: amplitudes[k], j: r.measured.j});
  }
  const stored = (await request(svc.base, 'GET', '/v1/campaigns/' + c.id)).json;
  // The perturbation runs lie on the line too when their phase (0 for sine, 30 deg for cosine) is the step's.
  const gap = (a, b) => { const d = (((a - b) % 120) + 120) % 120; return Math.min(d, 120 - d); };
  const onLine = stored.runs.filter((r) => r.kind === 'perturbation' && gap(r.hhc[0].phase_deg, step.phase_deg) <= 0.5).length;
  await page.click(`#campaign_list tr[data-id="${c.id}"] a`);
  await page.waitForFunction(() => document.querySelectorAll('#runs tbody tr').length === 6, null, {timeout: 20000});
  await page.click('#identify');
  await page.waitForSelector('#identification:not([hidden])');
  await page.waitForFunction((n) => document.querySelectorAll('#conf_plot circle.conf-point:not(.key)').length === n
                                   && document.querySelector('#conf_plot line.conf-step')
                                   && document.querySelector('#conf_plot polyline.conf-model'), 1 + 3 + onLine, {timeout: 20000});
  const shown = await points();
  assert.equal(shown.length, 1 + 3 + onLine, 'the baseline and the three confirmation runs');
  assert.deepEqual(shown.find((p) => p.amplitude === 0).run, stored.runs.find((r) => r.kind === 'baseline').id);
  for (const p of posted) {
    const q = shown.find((s) => s.run === p.id);
    assert.ok(q, `run at ${p.amplitude} deg plotted`);
    assert.equal(q.amplitude, p.amplitude);
    assert.ok(Math.abs(q.j - p.j) <= 1e-12 * p.j, `measured J ${q.j} vs ${p.j}`);
  }
  assert.ok(posted[1].j < posted[0].j && posted[1].j < posted[2].j, `J at 0.5, 1, 1.5 of the optimum: ${posted.map((p) => p.j)}`);
  // The model curve: 13 amplitudes from 0 to 1.6 times the largest amplitude plotted.
  const curve = await page.$eval('#conf_plot polyline.conf-model', (p) => ({
    count: Number(p.dataset.count), xs: p.getAttribute('points').trim().split(/\s+/).map((xy) => Number(xy.split(',')[0])),
  }));
  assert.equal(curve.count, 13);
  assert.equal(curve.xs.length, 13);
  for (let k = 1; k < 13; ++k) assert.ok(curve.xs[k] > curve.xs[k - 1]);
  const axis = await page.$$eval('#conf_plot text.axis-label', (t) => t.map((x) => x.textContent));
  assert.ok(axis.some((t) => /amplitude.*\(deg\)/.test(t)), axis.join(' | '));
  assert.ok(axis.some((t) => /J.*non-dimensional/.test(t)), axis.join(' | '));

  // Another phase: the confirmation runs are off the line, the baseline stays; back again, they return.
  await page.fill('#conf_phase', String(step.phase_deg + 20));
  await page.waitForFunction(() => [...document.querySelectorAll('#conf_plot circle.conf-point:not(.key)')]
    .every((c) => !c.classList.contains('other')));
  assert.ok((await points()).some((p) => p.amplitude === 0));
  await page.fill('#conf_phase', String(step.phase_deg));
  await page.waitForFunction((n) => document.querySelectorAll('#conf_plot circle.conf-point:not(.key)').length === n
                                   && document.querySelector('#conf_plot polyline.conf-model'), 1 + 3 + onLine);

  // An amplitude out of the contract's range: the message beside the field names it.
  await page.fill('#conf_amplitudes', '1, 45');
  await page.click('#order_confirmation');
  await page.waitForFunction(() => /2 of 2: .*you gave 45/.test(document.querySelector('#conf_amplitudes + .msg')?.textContent || ''));
  assert.equal(await page.isDisabled('#order_confirmation'), false);
  assert.deepEqual(errors, []);
  await page.screenshot({path: tempDir('cyclo-shot-') + '/confirmation.png', fullPage: true});
  await page.close();
});

// ---------- issue 11: the defects, each at 1280 px and at 390 px ----------

const WIDTHS = [1280, 390];
const S = contract.components.schemas;
const BACKGROUND = [246, 248, 250];  // the 3D view's clear colour (service/web/lib/view3d.js)

async function open(pathAndQuery, width) {
  const context = await browser.newContext({viewport: {width, height: 860}, acceptDownloads: true});
  const page = await context.newPage();
  const log = {errors: [], requests: [], bad: []};
  page.on('pageerror', (e) => log.errors.push(String(e)));
  page.on('request', (r) => log.requests.push(r));
  page.on('response', (r) => { if (r.status() >= 400) log.bad.push(`${r.status()} ${r.request().method()} ${new URL(r.url()).pathname}`); });
  await page.goto(svc.base + pathAndQuery);
  await page.waitForSelector('body[data-ready=true]');
  return {context, page, log};
}

async function assertNoHorizontalScroll(page, what) {
  const [sw, iw] = await page.evaluate(() => [document.documentElement.scrollWidth, window.innerWidth]);
  assert.ok(sw <= iw, `${what}: the page is ${sw} px wide in a ${iw} px window`);
}

// Where a field's message stands: its top below the field's bottom and its left edge's offset (px).
async function messageGap(page, fieldSel) {
  return page.$eval(fieldSel, (f) => {
    const m = f.nextElementSibling;
    const a = f.getBoundingClientRect(), b = m.getBoundingClientRect();
    return {dy: b.top - a.bottom, dx: Math.abs(b.left - a.left), visible: b.height > 0 && m.classList.contains('msg'), text: m.textContent};
  });
}
const assertBeside = (g, what) => assert.ok(g.visible && g.dy >= -1 && g.dy < 12 && g.dx < 4, `${what}: message not directly under its field ${JSON.stringify(g)}`);

async function inViewport(page, sel) {
  return page.$eval(sel, (e) => { const r = e.getBoundingClientRect(); return r.top >= -2 && r.top < innerHeight - 40; });
}

const postsTo = (log, p) => log.requests.filter((r) => r.method() === 'POST' && new URL(r.url()).pathname === p);

// Every POST the page made carried a JSON body with Content-Type: application/json.
function assertJsonPosts(log) {
  const all = log.requests.filter((x) => x.method() === 'POST');
  for (const r of all) {
    assert.match(r.headers()['content-type'] || '', /^application\/json/, r.url());
    JSON.parse(r.postData());
  }
  return all.length;
}

// Every form control has a name a screen reader reads: a <label>, aria-label or aria-labelledby.
async function unnamedControls(page) {
  return page.$$eval('input, select, textarea, button', (els) => els.filter((e) => {
    if (e.type === 'hidden' || e.closest('[hidden]') && !e.closest('template')) return false;
    const named = (e.labels && e.labels.length) || e.getAttribute('aria-label') || e.getAttribute('aria-labelledby') ||
                  (e.tagName === 'BUTTON' && e.textContent.trim());
    return !named;
  }).map((e) => e.id || e.outerHTML.slice(0, 80)));
}

async function assertFavicon(page, log) {
  const href = await page.getAttribute('link[rel=icon]', 'href');
  assert.match(href, /^data:image\/svg\+xml,/);
  assert.match(decodeURIComponent(href.slice('data:image/svg+xml,'.length)), /^<svg [^>]*viewBox/);
  assert.ok(!log.requests.some((r) => new URL(r.url()).pathname === '/favicon.ico'), 'no /favicon.ico request');
}

async function predictOnPage(page) {
  await page.click('#predict');
  await page.waitForFunction(() => !document.querySelector('#prediction').hidden && !document.querySelector('#prediction').classList.contains('stale') &&
                                    !document.querySelector('#predict').disabled, null, {timeout: 60000});
}

for (const width of WIDTHS) {
  test(`form at ${width} px: text that is not a number is an error on its field; an empty field shows and sends the contract's default`, async () => {
    const {context, page, log} = await open('/', width);
    const rotor = S.Rotor.properties, op = S.OperatingPoint.properties;
    for (const bad of ['six hundred', '0.2e', '1,5']) {
      await page.fill('#rpm', bad);
      await page.click('#predict');
      await page.waitForSelector('#rpm.invalid');
      const g = await messageGap(page, '#rpm');
      assert.match(g.text, new RegExp(`“${bad}” is not a number`));
      assertBeside(g, bad);
      assert.ok(await inViewport(page, '#rpm'), 'the field with the error is in view');
    }
    assert.match(await page.textContent('#rpm + .msg'), /use a point for decimals \(1\.5\)/);
    assert.equal(postsTo(log, '/v1/performance').length + postsTo(log, '/v1/cam-previews').length, 0, 'nothing sent');
    assert.match(await page.textContent('#status'), /fields need attention/);
    // Empty fields show the default they use (the contract's) and send it.
    for (const id of ['rpm', 'span_m', 'blade_count']) await page.fill('#' + id, '');
    assert.equal(await page.getAttribute('#rpm', 'placeholder'), `${op.rpm.default} (default)`);
    assert.equal(await page.getAttribute('#span_m', 'placeholder'), `${rotor.span_m.default} (default)`);
    assert.match(await page.textContent('#span_m-hint'), new RegExp(`empty = ${rotor.span_m.default}$`));
    assert.equal(await page.$$eval('#form .invalid', (e) => e.length), 0, 'an empty field with a default is no error');
    await predictOnPage(page);
    const sent = postsTo(log, '/v1/cam-previews')[0].postDataJSON();
    assert.equal(sent.operating_point.rpm, op.rpm.default);
    assert.equal(sent.rotor.span_m, rotor.span_m.default);
    assert.equal(sent.rotor.blade_count, rotor.blade_count.default);
    assert.equal(sent.cam.bolts.count, S.CamOptions.properties.bolts.properties.count.default);
    assert.ok(assertJsonPosts(log) >= 3);
    // A whole number where the contract wants one; an amplitude in an HHC row is required (no default).
    await page.fill('#blade_count', '2.5');
    assert.match((await messageGap(page, '#blade_count')).text, /enter a whole number/);
    await page.fill('#hhc_table tbody tr:first-child input[data-col=amplitude]', '');
    await page.click('#predict');
    await page.waitForSelector('#hhc_table input[data-col=amplitude].invalid');
    assert.match(await page.textContent('#hhc_table input[data-col=amplitude] + .msg'), /^required: from 0 to 30$/);
    await assertNoHorizontalScroll(page, 'the form with errors');
    assert.deepEqual(log.errors, []);
    await context.close();
  });

  test(`form at ${width} px: the service's error stands once, in plain words, beside its field`, async () => {
    const {context, page, log} = await open('/', width);
    const direct = await request(svc.base, 'POST', '/v1/performance', {body: {operating_point: {pitch: {amplitude_deg: 80}}}});
    assert.equal(direct.status, 422);
    const expected = direct.json.errors[0].expected;
    await page.fill('#amplitude_deg', '80');
    await page.click('#predict');
    await page.waitForSelector('#amplitude_deg.invalid', {timeout: 20000});
    const g = await messageGap(page, '#amplitude_deg');
    assert.equal(g.text, `Expected ${expected}; you gave 80.`);
    assertBeside(g, 'amplitude');
    assert.ok(await inViewport(page, '#amplitude_deg'));
    const text = await page.evaluate(() => document.body.innerText);
    assert.equal(text.split(expected).length - 1, 1, 'the message stands once');
    assert.doesNotMatch(text, /Unprocessable|\/operating_point|got null|null null/);
    assert.match(await page.textContent('#status'), /a field needs attention/);
    assert.deepEqual(log.errors, []);
    await context.close();
  });

  test(`form at ${width} px: the optimiser's report, and the cam panel always shows the cam of the inputs on screen`, async () => {
    const {context, page, log} = await open('/', width);
    await page.check('input[name=hhc_mode][value=optimise]');
    await page.selectOption('#opt_method', 'single_step');
    await page.fill('#opt_harmonics', '3');
    await page.click('#optimise');
    await page.waitForSelector('#optimisation:not([hidden])', {timeout: 60000});
    await page.waitForFunction(() => !document.querySelector('#order').disabled, null, {timeout: 60000});
    const direct = (await request(svc.base, 'POST', '/v1/optimisations', {body: postsTo(log, '/v1/optimisations')[0].postDataJSON()})).json;
    assert.equal(await page.textContent('#opt_badge'), direct.status.replace(/_/g, ' '));
    assert.match(await page.textContent('#opt_message'), new RegExp(direct.message.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')));
    const value = (sel) => page.$eval(sel, (td) => Number(td.dataset.value));
    assert.equal(await value('#opt_table tr[data-row=baseline] td:nth-of-type(1)'), direct.objective.baseline_j);
    assert.equal(await value('#opt_table tr[data-row=optimised] td:nth-of-type(1)'), direct.objective.optimised_j);
    assert.equal(await value('#opt_table tr[data-row=linear] td:nth-of-type(1)'), direct.linear_prediction.j, 'the linear prediction beside the re-run');
    assert.deepEqual(await page.$$eval('#opt_constraints tbody tr', (r) => r.map((tr) => tr.dataset.constraint)), direct.constraints.map((c) => c.name));
    for (const c of direct.constraints) {
      const row = `#opt_constraints tr[data-constraint="${c.name}"]`;
      assert.equal(await value(`${row} td:nth-of-type(3)`), c.value);
      assert.equal(await value(`${row} td:nth-of-type(4)`), c.limit);
      assert.match(await page.textContent(`${row} td:nth-of-type(1)`), c.satisfied ? /holds/ : /violated/);
    }
    assert.match(await page.textContent('#opt_weights'), /output weights Wz\s*not given: Diagonal of Wz/);
    assert.match(await page.textContent('#opt_weights'), /largest amplitude\s*10 deg per harmonic/);

    // Order: the panel shows that cam, scrolled into view, with all four files.
    await page.click('#order');
    await page.waitForSelector('#ordered[data-cam]', {timeout: 60000});
    const first = await page.getAttribute('#ordered', 'data-cam');
    assert.ok(await inViewport(page, '#ordered'), 'the ordered cam is in view');
    const links = (await request(svc.base, 'GET', '/v1/cams/' + first)).json.links;
    for (const [id, key] of [['dl_stl', 'stl'], ['dl_3mf', '3mf'], ['dl_dxf', 'dxf'], ['dl_svg', 'preview'], ['dl_departure', 'departure']])
      assert.equal(await page.getAttribute('#' + id, 'href'), links[key]);
    await assertNoHorizontalScroll(page, 'after ordering');

    // Re-optimised with a smaller largest amplitude: new inputs, so no cam yet and no links to the old one.
    await page.fill('#opt_max_amplitude', '1');
    await page.click('#optimise');
    await page.waitForFunction(() => !document.querySelector('#ordered').dataset.cam, null, {timeout: 60000});
    await page.waitForFunction(() => !document.querySelector('#order').disabled, null, {timeout: 60000});
    assert.equal(await page.getAttribute('#dl_stl', 'href'), null, 'no link to the previous cam');
    assert.match(await page.textContent('#ordered_state'), new RegExp(`No cam for the current inputs yet.*${first}.*other inputs`));
    const second = (await request(svc.base, 'POST', '/v1/optimisations', {body: postsTo(log, '/v1/optimisations')[1].postDataJSON()})).json;
    assert.match(second.message, /scaled back to its limit/);
    assert.match(await page.textContent('#opt_message'), /scaled back to its limit/);
    await page.click('#order');
    await page.waitForFunction((old) => document.querySelector('#ordered').dataset.cam && document.querySelector('#ordered').dataset.cam !== old, first, {timeout: 60000});
    const again = await page.getAttribute('#ordered', 'data-cam');
    assert.notEqual(again, first);
    assert.equal(await page.getAttribute('#dl_stl', 'href'), `/v1/cams/${again}/cam.stl`);
    const stored = (await request(svc.base, 'GET', '/v1/cams/' + again)).json.manifest;
    const amp = stored.pitch.hhc.find((h) => h.harmonic === 3).amplitude_deg;
    assert.ok(Math.abs(amp - 1) < 1e-6, `the cam ordered is the one of the inputs shown (3/Rev ${amp} deg)`);
    assert.ok(await inViewport(page, '#ordered'));

    // The stale-link case: any change of the inputs takes the cam off the panel; undone, it is back.
    await page.fill('#rpm', '650');
    await page.waitForFunction(() => !document.querySelector('#ordered').dataset.cam);
    assert.equal(await page.getAttribute('#dl_stl', 'href'), null);
    assert.equal(await page.isDisabled('#order'), true, 'predict first');
    await page.fill('#rpm', '600');
    await page.waitForFunction((id) => document.querySelector('#ordered').dataset.cam === id, again);
    assertJsonPosts(log);
    assert.deepEqual(log.errors, []);
    await context.close();
  });

  test(`form at ${width} px: checks with value, limit, margin and where; a warning is a warning; readable plots`, async () => {
    const {context, page, log} = await open('/', width);
    await predictOnPage(page);
    const preview = (await request(svc.base, 'POST', '/v1/cam-previews', {body: postsTo(log, '/v1/cam-previews')[0].postDataJSON()})).json;
    const checks = preview.manifest.checks;
    assert.ok(checks.some((c) => c.severity === 'warning'), 'the default cam has a warning (pressure angle above 45 deg)');
    for (const c of checks) {
      const row = `#checks tr[data-check="${c.name}"]`;
      const sev = await page.getAttribute(row, 'data-severity');
      assert.equal(sev, c.passed === false ? 'error' : c.severity, c.name);
      const cells = await page.$eval(row, (tr) => [...tr.cells].map((td) => ({text: td.textContent, value: td.dataset.value})));
      const [state, , val, lim, mar, where] = cells;
      if (c.severity === 'warning') {
        assert.match(state.text, /⚠ warning/);
        assert.doesNotMatch(state.text, /✓/, 'a warning is not a tick');
      }
      if (isFinite(c.value) && c.value !== null) assert.equal(Number(val.value), c.value, `${c.name} value`);
      if (c.limit !== null) assert.equal(Number(lim.value), c.limit, `${c.name} limit`);
      if (c.margin !== null) assert.equal(Number(mar.value), c.margin, `${c.name} margin`);
      assert.ok(where.text.startsWith(c.where), `${c.name} where`);
    }
    const limitText = (name) => page.textContent(`#checks tr[data-check="${name}"] td.limit`);
    assert.match(await limitText('radius_of_curvature'), /^≥ /, 'a minimum');
    assert.match(await limitText('pressure_angle'), /^≤ /, 'a maximum');
    assert.equal(await page.textContent('#checks tr[data-check=solid_valid] td.value'), 'yes');
    assert.doesNotMatch(await page.textContent('#checks'), /\b1 bool\b/);
    assert.match(await page.textContent('#checks tr[data-check=wall_bore] td.name'), /^Wall from the groove to the bore/);
    assert.match(await page.textContent('#checks_summary'), new RegExp(`${checks.filter((c) => c.severity === 'warning').length} warning`));

    // Ticks: zero is "0", no exponent notation on the axes, enough ticks on the pitch plot.
    const yTicks = (host) => page.$$eval(`${host} svg text.tick[text-anchor=end]`, (t) => t.map((x) => x.textContent));
    const bars = await yTicks('#bars');
    assert.ok(bars.includes('0'), bars.join(' '));
    assert.ok(bars.every((t) => !/e[-+]?\d/.test(t)), bars.join(' '));
    assert.ok((await yTicks('#pitch_plot')).length >= 4, (await yTicks('#pitch_plot')).join(' '));
    // Every chart label is drawn at 10 px or more.
    const small = await page.$$eval('.plot svg.chart text', (ts) => ts.map((t) => {
      const px = parseFloat(getComputedStyle(t).fontSize) * t.ownerSVGElement.getScreenCTM().a;
      return [t.textContent, px];
    }).filter(([, px]) => px < 10));
    assert.deepEqual(small, []);
    // The groove preview: its text moved into the legend under it, a scale bar with a readable label.
    assert.equal(await page.$$eval('#groove svg text', (t) => t.filter((x) => !x.closest('.scale-bar')).length), 0);
    const bar = await page.$eval('#groove .scale-bar', (g) => {
      const t = g.querySelector('text');
      return {mm: Number(g.dataset.mm), label: t.textContent, px: parseFloat(t.getAttribute('font-size')) * t.ownerSVGElement.getScreenCTM().a};
    });
    assert.ok(bar.mm > 0 && bar.label === `${bar.mm} mm` && bar.px >= 11, JSON.stringify(bar));
    assert.match(await page.textContent('#groove_legend'), /groove centreline.*baseline circle/);
    assert.match(await page.textContent('#groove_legend'), new RegExp(`scale bar: ${bar.mm} mm`));
    await assertNoHorizontalScroll(page, 'the prediction');

    // A small rotor with 30 bolt holes: the holes crowd each other. The failure is marked as one, the cam
    // cannot be ordered, and the advice names no member the form lacks (the pitch circle is computed here).
    await page.fill('#radius_m', '0.03');
    await page.fill('#chord_m', '0.01');
    await page.fill('#amplitude_deg', '20');
    await page.fill('#bolt_count', '30');
    await predictOnPage(page);
    assert.equal(await page.getAttribute('#checks tr[data-check=wall_bolt_holes]', 'data-severity'), 'error');
    assert.match(await page.textContent('#checks tr[data-check=wall_bolt_holes] td.state'), /✗ fails/);
    const advice = await page.textContent('#checks tr[data-check=wall_bolt_holes] .advice');
    assert.match(advice, /fewer or smaller bolt holes/);
    assert.doesNotMatch(advice, /pitch_circle|\b[a-z]+(\.[a-z_]+)+\b|_mm\b/, 'no request member the form has no field for');
    assert.equal(await page.isDisabled('#order'), true);
    assert.match(await page.textContent('#order_why'), /fails 1 check/);
    assert.match(await page.textContent('#status'), /The cam fails 1 check: Wall around the bolt holes/);
    assert.deepEqual(log.errors, []);
    await context.close();
  });

  test(`form at ${width} px: past cams named by speed, pitch and HHC, reopened in the form; buttons, labels, favicon`, async () => {
    const body = {operating_point: {rpm: 750, pitch: {amplitude_deg: 35}}, hhc: [{harmonic: 3, sine_deg: 1, cosine_deg: 1}],
                  cam: {bearing_od_mm: 10, min_wall_mm: 2}};
    const cam = await post('/v1/cams', body);
    const {context, page, log} = await open('/', width);
    await assertFavicon(page, log);
    assert.deepEqual(await unnamedControls(page), []);
    assert.equal(await page.isDisabled('#order'), true, 'nothing to order before a prediction');
    assert.match(await page.textContent('#order_why'), /Predict first/);
    assert.equal(await page.isDisabled('#compare_go'), true, 'nothing to compare yet');
    await page.getByLabel('HHC row 1: amplitude in degrees').fill('2.5');
    // theta_3 = 1 sin 3psi + 1 cos 3psi = sqrt(2) sin(3 (psi + 15 deg)).
    const row = `#cam_list tr[data-id="${cam.id}"]`;
    await page.waitForSelector(row);
    const text = await page.textContent(row);
    assert.match(text, /750 RPM, 35\.0°/);
    assert.match(text, /3\/Rev 1\.41° at 15\.0°/);
    assert.match(text, new RegExp(cam.manifest.performance.vibration.j.toExponential(3).replace('+', '\\+')));
    await assertNoHorizontalScroll(page, 'the list of past cams');
    await page.fill('#cam_label', 'typed before reopening');
    await page.click(`${row} button.reopen`);
    assert.equal(await page.inputValue('#cam_label'), '', 'the reopened cam has no label: the field is emptied');
    assert.equal(await page.inputValue('#rpm'), '750');
    assert.equal(await page.inputValue('#amplitude_deg'), '35');
    assert.equal(await page.inputValue('#phase_deg'), '', 'not in the request: empty, the default shown');
    const rows = await page.$$eval('#hhc_table tbody tr', (trs) => trs.map((tr) => [...tr.querySelectorAll('input')].map((i) => Number(i.value))));
    assert.equal(rows.length, 1);
    assert.equal(rows[0][0], 3);
    assert.ok(Math.abs(rows[0][1] - Math.SQRT2) < 1e-9 && Math.abs(rows[0][2] - 15) < 1e-9, rows.join(' '));
    assert.match(await page.textContent('#extras_text'), /cam\.min_wall_mm = 2/);
    assert.equal(await page.getAttribute('#ordered', 'data-cam'), cam.id, 'the panel shows the cam whose inputs the form holds');
    await predictOnPage(page);
    const sent = postsTo(log, '/v1/cam-previews')[0].postDataJSON();
    assert.equal(sent.cam.min_wall_mm, 2, 'a member with no field is kept');
    assert.equal(sent.operating_point.rpm, 750);
    assert.equal(await page.getAttribute('#ordered', 'data-cam'), cam.id);
    await page.click('#extras_drop');
    await page.waitForFunction(() => !document.querySelector('#ordered').dataset.cam);
    assert.deepEqual(log.errors, []);
    await context.close();
  });

  test(`form at ${width} px: a label and notes when ordering, shown under past cams and edited there`, async () => {
    const count = async () => (await request(svc.base, 'GET', '/v1/cams?limit=100')).json.items.length;
    const {context, page, log} = await open('/', width);
    await assertNoHorizontalScroll(page, 'the form with its label and notes');
    await predictOnPage(page);
    // A label of 121 characters: the service's error beside the label field, and no cam stored.
    const stored = await count();
    await page.fill('#cam_label', 'x'.repeat(121));
    await page.click('#order');
    await page.waitForFunction(() => document.querySelector('#cam_label').classList.contains('invalid'));
    const gap = await messageGap(page, '#cam_label');
    assertBeside(gap, 'the label');
    assert.match(gap.text, /120 characters/);
    assert.equal(await count(), stored, 'a refused label stores nothing');
    const label = `3/Rev 2.15° at 9.1°, rig A (${width} px)`;
    await page.fill('#cam_label', label);
    await page.fill('#cam_notes', 'printed 2 Dec\nshimmed 0.1 mm');
    await page.click('#order');
    await page.waitForFunction(() => document.querySelector('#ordered').dataset.cam, null, {timeout: 60000});
    const id = await page.getAttribute('#ordered', 'data-cam');
    const sent = postsTo(log, '/v1/cams').at(-1).postDataJSON();
    assert.equal(sent.label, label);
    assert.equal(sent.notes, 'printed 2 Dec\nshimmed 0.1 mm');
    const row = `#cam_list tr[data-id="${id}"]`;
    await page.waitForSelector(row);
    assert.equal(await page.textContent(`${row} .label-text`), label);
    assert.equal(await page.textContent(`${row} .notes-text`), 'printed 2 Dec\nshimmed 0.1 mm');
    await assertNoHorizontalScroll(page, 'the past cams with a label');
    const ordered = (await request(svc.base, 'GET', `/v1/cams/${id}`)).json;
    // Reopening the cam copies its label and notes into the form with its inputs.
    await page.fill('#cam_label', '');
    await page.fill('#cam_notes', '');
    await page.click(`${row} button.reopen`);
    assert.equal(await page.inputValue('#cam_label'), label);
    assert.equal(await page.inputValue('#cam_notes'), 'printed 2 Dec\nshimmed 0.1 mm');
    // Edit: the label changes, the notes are cleared; the cam's manifest is the one it was ordered with.
    await page.click(`${row} button.edit-label`);
    await page.fill(`${row} .edit-label-input`, 'rig A, reprinted');
    await page.fill(`${row} .edit-notes-input`, '');
    await assertNoHorizontalScroll(page, 'the label editor');
    await page.click(`${row} button.save-label`);
    await page.waitForFunction((sel) => document.querySelector(sel + ' .label-text')?.textContent === 'rig A, reprinted', row);
    assert.equal(await page.$(`${row} .notes-text`), null);
    const edited = (await request(svc.base, 'GET', `/v1/cams/${id}`)).json;
    assert.equal(edited.label, 'rig A, reprinted');
    assert.equal(edited.notes, null);
    assert.deepEqual(edited.manifest, ordered.manifest);
    // Reopened after the edit: the edited label, no notes.
    await page.fill('#cam_notes', 'left over');
    await page.click(`${row} button.reopen`);
    assert.equal(await page.inputValue('#cam_label'), 'rig A, reprinted');
    assert.equal(await page.inputValue('#cam_notes'), '');
    assert.deepEqual(await unnamedControls(page), []);
    assert.deepEqual(log.errors, []);
    await context.close();
  });

  test(`form at ${width} px: compare predictions and a stored cam: pitch schedules, Δθ, harmonics, side by side`, async () => {
    const cam = await post('/v1/cams', {...CASE, hhc: [{harmonic: 6, amplitude_deg: 1.5, phase_deg: 20}]});
    const {context, page, log} = await open('/', width);
    await predictOnPage(page);  // the form's default: 3/Rev 2 deg at 10 deg
    await page.click('#hhc_table tbody tr:first-child button.remove');
    await predictOnPage(page);  // no HHC
    await page.check('#predictions li[data-prediction="1"] input');
    assert.equal(await page.isDisabled('#compare_go'), true, 'one ticked');
    await page.check('#predictions li[data-prediction="2"] input');
    await page.check(`#cam_list tr[data-id="${cam.id}"] input.pick`);
    await page.click('#compare_go');
    await page.waitForSelector('#compare_result[data-count="3"]', {timeout: 60000});
    assert.equal(await page.$$eval('#cmp_pitch polyline[data-series]', (p) => p.length), 3);
    // The HHC part of a schedule without HHC is zero: a flat line; the others are not flat.
    const spread = await page.$$eval('#cmp_dtheta polyline[data-series]', (ps) => ps.map((p) => {
      const ys = p.getAttribute('points').trim().split(/\s+/).map((xy) => Number(xy.split(',')[1]));
      return Math.max(...ys) - Math.min(...ys);
    }));
    assert.ok(spread[1] < 0.11, `no HHC: flat (${spread[1]} px)`);
    assert.ok(spread[0] > 10 && spread[2] > 10, spread.join(' '));
    assert.ok(await svgHasContent(page, '#cmp_harmonics') > 3 * 10);
    // The table: J of each from the model, as the service gives it for the same schedule (the page's
    // requests spell out every default and ask for the time history: equal to round-off).
    const REL = 1e-12;
    const js = await page.$$eval('#cmp_table tbody tr', (trs) => trs.map((tr) => Number(tr.cells[7].dataset.value)));
    const jOf = async (hhc) => (await post('/v1/performance', {...CASE, hhc})).vibration.j;
    const near = (a, b, what) => assert.ok(Math.abs(a - b) <= REL * Math.abs(b), `${what}: ${a} vs ${b}`);
    near(js[0], await jOf([{harmonic: 3, amplitude_deg: 2, phase_deg: 10}]), 'prediction 1');
    near(js[1], await jOf([]), 'prediction 2');
    const camHhc = cam.manifest.pitch.hhc.map((h) => ({harmonic: h.harmonic, sine_deg: h.sine_deg, cosine_deg: h.cosine_deg}));
    near(js[2], await jOf(camHhc), 'the stored cam');
    await assertNoHorizontalScroll(page, 'the comparison');
    assertJsonPosts(log);
    assert.deepEqual(log.errors, []);
    await context.close();
  });

  test(`form at ${width} px: a 3D view of the stored part, drawn from its STL`, async () => {
    const cam = await post('/v1/cams', {...CASE, hhc: [{harmonic: 3, amplitude_deg: 2, phase_deg: 10}]});
    const stl = (await request(svc.base, 'GET', cam.links.stl)).bytes;
    const triangles = stl.readUInt32LE(80);
    for (const query of ['', '?renderer=canvas']) {
      const {context, page, log} = await open('/' + query, width);
      await page.click(`#cam_list tr[data-id="${cam.id}"] button.view3d`);
      await page.waitForSelector('#part_info[data-triangles]', {timeout: 30000});
      assert.equal(Number(await page.getAttribute('#part_info', 'data-triangles')), triangles);
      const info = await page.textContent('#part_info');
      assert.match(info, new RegExp(`^${triangles} triangles`));
      // The extent along the rotor axis is the plate thickness; the volume the solid check's.
      const [, , dz] = info.match(/· (\S+) × (\S+) × (\S+) mm/).slice(1).map(Number);
      assert.ok(Math.abs(dz - cam.manifest.geometry.plate_thickness_mm) < 0.05, info);
      const vol = Number(info.match(/volume (\S+) mm³/)[1]);
      assert.ok(Math.abs(vol / cam.manifest.geometry.mesh.volume_mm3 - 1) < 1e-3, `${vol} vs ${cam.manifest.geometry.mesh.volume_mm3}`);
      const renderer = await page.getAttribute('#part_canvas', 'data-renderer');
      if (query) assert.equal(renderer, 'canvas');
      const picture = () => page.$eval('#part_canvas', (c, bg) => {
        const copy = document.createElement('canvas');
        copy.width = c.width;
        copy.height = c.height;
        const ctx = copy.getContext('2d');
        ctx.drawImage(c, 0, 0);
        const d = ctx.getImageData(0, 0, c.width, c.height).data;
        let part = 0, hash = 0;
        for (let k = 0; k < d.length; k += 4) {
          if (Math.abs(d[k] - bg[0]) + Math.abs(d[k + 1] - bg[1]) + Math.abs(d[k + 2] - bg[2]) > 12) ++part;
          hash = (hash * 31 + d[k] + 7 * d[k + 1] + 13 * d[k + 2]) % 1000000007;
        }
        return {share: part / (d.length / 4), hash};
      }, BACKGROUND);
      const before = await picture();
      assert.ok(before.share > 0.05, `${renderer}: ${(100 * before.share).toFixed(1)} % of the pixels show the part`);
      const box = await page.$eval('#part_canvas', (c) => { const r = c.getBoundingClientRect(); return {x: r.x + r.width / 2, y: r.y + r.height / 2}; });
      await page.mouse.move(box.x, box.y);
      await page.mouse.down();
      await page.mouse.move(box.x + 80, box.y + 30, {steps: 4});
      await page.mouse.up();
      const after = await picture();
      assert.notEqual(after.hash, before.hash, 'dragging turns the part');
      assert.ok(after.share > 0.05);
      await page.click('#part [data-view=top]');
      await assertNoHorizontalScroll(page, 'the 3D view');
      assert.deepEqual(log.errors, []);
      await context.close();
    }
  });

  test(`campaign page at ${width} px: the case as a table, errors beside their fields, buttons that can work, labels`, async () => {
    const c = await post('/v1/campaigns', {name: `layout campaign ${width}`, case: {...CASE, rotor: {span_m: 0.25}}});
    await post(`/v1/campaigns/${c.id}/runs`, {kind: 'baseline', hhc: [], reduction: {record: {units: {time: 's', force: 'N', torque: 'N m'}, csv: recordCsv()}}});
    const {context, page, log} = await open('/campaigns#' + c.id, width);
    await page.waitForFunction((name) => document.querySelector('#campaign_title').textContent === name, c.name);
    await assertFavicon(page, log);
    assert.deepEqual(await unnamedControls(page), []);
    for (const name of ['time unit', 'force unit', 'torque unit']) assert.equal(await page.getByLabel(name).count(), 1, name);
    // The case: given members and the contract's defaults, marked as such.
    const caseRow = (p) => page.$eval(`#case_table tr[data-pointer="${p}"]`, (tr) => ({value: JSON.parse(tr.cells[1].dataset.value), note: tr.cells[2].textContent}));
    assert.deepEqual(await caseRow('/operating_point/rpm'), {value: 600, note: 'given'});
    assert.deepEqual(await caseRow('/rotor/span_m'), {value: 0.25, note: 'given'});
    assert.deepEqual(await caseRow('/rotor/radius_m'), {value: S.Rotor.properties.radius_m.default, note: 'default'});
    assert.doesNotMatch(await page.textContent('#detail'), /\{"operating_point"/, 'no raw JSON');
    // Buttons work only when they can.
    assert.equal(await page.isDisabled('#identify'), true);
    assert.match(await page.textContent('#ident_why'), /1 baseline and 0 perturbation runs/);
    assert.equal(await page.isDisabled('#add_run'), true);
    assert.equal(await page.isDisabled('#order_confirmation'), true);
    await page.fill('#new_name', '');
    assert.equal(await page.isDisabled('#create'), true);
    await page.fill('#new_name', 'x');
    assert.equal(await page.isDisabled('#create'), false);
    assert.equal(await page.isDisabled('#cal_create'), true);
    // The record run's details fit the screen.
    await page.click('#runs tbody tr:first-child');
    await page.waitForSelector('#run_reduction:not([hidden])', {timeout: 20000});
    await assertNoHorizontalScroll(page, 'a run with its reduction');
    // A run the service refuses (an HHC input above the contract's 30 deg): the message beside the HHC field.
    await page.click('#add_run_box summary');
    await page.selectOption('#run_kind', 'other');
    await page.fill('#run_hhc', '3: 45, 0');
    await page.setInputFiles('#run_file', {name: 'run.csv', mimeType: 'text/csv', buffer: Buffer.from(recordCsv())});
    assert.equal(await page.isDisabled('#add_run'), false);
    await page.click('#add_run');
    await page.waitForSelector('#run_hhc.invalid', {timeout: 20000});
    const g = await messageGap(page, '#run_hhc');
    assertBeside(g, 'run hhc');
    assert.match(g.text, /30.*you gave 45/);
    assert.doesNotMatch(g.text, /\/hhc|Unprocessable/);
    assert.ok(await inViewport(page, '#run_hhc'));
    assert.match(await page.textContent('#run_status'), /a field needs attention/);
    assert.equal((await request(svc.base, 'GET', '/v1/campaigns/' + c.id)).json.runs.length, 1, 'nothing stored');
    // Perturbation amplitudes out of range: beside the field, nothing sent.
    const before = postsTo(log, c.id ? `/v1/campaigns/${c.id}/perturbation-cams` : '').length;
    await page.fill('#pert_amplitudes', '2, 45');
    await page.click('#order_perturbation');
    await page.waitForSelector('#pert_amplitudes.invalid');
    assertBeside(await messageGap(page, '#pert_amplitudes'), 'perturbation amplitudes');
    assert.equal(postsTo(log, `/v1/campaigns/${c.id}/perturbation-cams`).length, before);
    await assertNoHorizontalScroll(page, 'the campaign with errors');
    // With perturbation runs, Identify works; the identification and a calibration's detail fit the screen.
    for (const hhc of [[{harmonic: 3, sine_deg: 3}], [{harmonic: 3, cosine_deg: 3}]]) {
      const z = (await post('/v1/performance', {...CASE, rotor: {span_m: 0.25}, hhc})).vibration.z;
      await post(`/v1/campaigns/${c.id}/runs`, {kind: 'perturbation', hhc, vibration: {z}});
    }
    const cal = `layout-${width}`;
    await post('/v1/calibrations', {name: cal, fx: {points: resonantTable()}});
    await page.reload();
    await page.waitForFunction((name) => document.querySelector('#campaign_title').textContent === name, c.name);
    assert.equal(await page.isDisabled('#identify'), false);
    assert.equal(await page.isHidden('#ident_why'), true);
    await page.click('#identify');
    await page.waitForSelector('#identification:not([hidden])', {timeout: 20000});
    await assertNoHorizontalScroll(page, 'the identification');
    await page.click(`#cal_list tr[data-name="${cal}"] a`);
    await page.waitForSelector('#cal_detail:not([hidden])');
    await assertNoHorizontalScroll(page, 'a calibration');
    assert.ok(await svgHasContent(page, '#cal_plot') > 10);
    assertJsonPosts(log);
    assert.deepEqual(log.bad, ['422 POST /v1/campaigns/' + c.id + '/runs']);
    assert.deepEqual(log.errors, []);
    await context.close();
  });
}

test('the field limits are the contract\'s: no copy in the pages, the page\'s YAML reader reads the contract as the yaml package does', async () => {
  // As an ES module whatever the Node version: a .js file outside a "type": "module" package is CommonJS to
  // Node 18 (Node 20.19 and later detect the module syntax). yaml.js imports nothing.
  const yamlSource = fs.readFileSync(path.join(SOURCE, 'service/web/lib/yaml.js'), 'utf8');
  const {parseYaml} = await import('data:text/javascript;base64,' + Buffer.from(yamlSource).toString('base64'));
  assert.deepEqual(parseYaml(fs.readFileSync(path.join(SOURCE, 'api/openapi.yaml'), 'utf8')), contract);
  for (const p of ['/', '/campaigns']) {
    const html = (await request(svc.base, 'GET', p)).text;
    assert.doesNotMatch(html, /\s(min|max|step)="/, `${p} holds no limit of its own`);
  }
  const limits = (s) => ({min: s.minimum ?? s.exclusiveMinimum ?? null, max: s.maximum ?? s.exclusiveMaximum ?? null,
                          type: s.type, minExclusive: s.exclusiveMinimum !== undefined});
  const op = S.OperatingPoint.properties, rotor = S.Rotor.properties, cam = S.CamOptions.properties;
  const onForm = {rpm: op.rpm, amplitude_deg: op.pitch.properties.amplitude_deg, phase_deg: op.pitch.properties.phase_deg,
                  radius_m: rotor.radius_m, span_m: rotor.span_m, chord_m: rotor.chord_m, blade_count: rotor.blade_count,
                  bearing_od_mm: cam.bearing_od_mm, clearance_mm: cam.clearance_mm, groove_depth_mm: cam.groove_depth_mm,
                  plate_thickness_mm: cam.plate_thickness_mm, bolt_count: cam.bolts.properties.count,
                  opt_max_amplitude: S.OptimisationRequest.properties.optimisation.properties.max_amplitude_deg.oneOf[0]};
  const {context, page} = await open('/', 1280);
  const shown = await page.$$eval('input[data-type]', (els) => Object.fromEntries(els.map((e) => [e.id, {
    min: e.dataset.min === '' ? null : Number(e.dataset.min), max: e.dataset.max === '' ? null : Number(e.dataset.max),
    type: e.dataset.type, minExclusive: e.dataset.minExclusive !== undefined}])));
  for (const [id, s] of Object.entries(onForm)) assert.deepEqual(shown[id], limits(s), id);
  assert.equal(await page.$$eval('[data-unbound]', (e) => e.length), 0);
  // The bolt count: the contract's 64, not the 24 the page used to hold.
  await page.fill('#bolt_count', String(cam.bolts.properties.count.maximum + 1));
  const bolts = cam.bolts.properties.count;
  assert.equal(await page.textContent('#bolt_count + .msg'), `must be from ${bolts.minimum} to ${bolts.maximum}; you gave ${bolts.maximum + 1}`);
  await page.fill('#bolt_count', String(cam.bolts.properties.count.maximum));
  assert.equal(await page.textContent('#bolt_count + .msg'), '');
  await context.close();
  const campaign = await open('/campaigns', 1280);
  const pert = contract.paths['/v1/campaigns/{id}/perturbation-cams'].post.requestBody.content['application/json'].schema.$ref.split('/').pop();
  const item = S[pert].properties.amplitudes_deg.items;
  assert.deepEqual(await campaign.page.$eval('#pert_amplitudes', (e) => [Number(e.dataset.max), e.dataset.minExclusive !== undefined]),
                   [item.maximum, item.exclusiveMinimum !== undefined]);
  assert.equal(await campaign.page.$$eval('[data-unbound]', (e) => e.length), 0);
  await campaign.context.close();
});

test('exports: a plot as a standalone SVG, a table as CSV', async () => {
  const {context, page, log} = await open('/', 1280);
  await predictOnPage(page);
  const saved = async (selector) => {
    const [download] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
    return {name: download.suggestedFilename(), text: fs.readFileSync(await download.path(), 'utf8')};
  };
  const svg = await saved('#pitch_head button[data-export=svg]');
  assert.equal(svg.name, 'pitch-schedule.svg');
  assert.match(svg.text, /^<\?xml[^>]*>\n<svg [^>]*xmlns="http:\/\/www\.w3\.org\/2000\/svg"/);
  assert.equal((svg.text.match(/<polyline /g) || []).length, 2, 'baseline and with HHC');
  assert.match(svg.text, /<style>[^<]*\.chart \.line-hhc/, 'the chart styles travel with it');
  const csv = await saved('#checks_head button[data-export=csv]');
  assert.equal(csv.name, 'cam-checks.csv');
  const lines = csv.text.trimEnd().split('\r\n');
  assert.match(lines[0], /^,check,value,limit,margin,/);
  const preview = (await request(svc.base, 'POST', '/v1/cam-previews', {body: postsTo(log, '/v1/cam-previews')[0].postDataJSON()})).json;
  assert.equal(lines.length, 1 + preview.manifest.checks.length);
  const pa = preview.manifest.checks.find((c) => c.name === 'pressure_angle');
  const row = lines.find((l) => l.includes('pressure_angle'));
  assert.ok(row.includes(`,${pa.value},${pa.limit},${pa.margin},`), `exact figures in ${row}`);
  const summary = await saved('#summary_head button[data-export=csv]');
  assert.match(summary.text, /^,baseline,with HHC,change\r\n/);
  await context.close();
});

// Issue 11 item 5, at both widths: a campaign's ordered cams are listed with it after a reload (kind, inputs,
// cam, when, files), a z vector typed in is a run, and the record's and the case's air are inputs. The
// expected cams are those the service answered when they were ordered.
for (const width of WIDTHS) {
  test(`campaign page at ${width} px: the campaign's cams after a reload, a typed z as a run, the air of a record`, async () => {
    const c = await post('/v1/campaigns', {name: `cams ${width}`, case: CASE, harmonics: [3]});
    const set = await post(`/v1/campaigns/${c.id}/perturbation-cams`, {harmonic: 3, amplitudes_deg: [2]});
    const z0 = (await post('/v1/performance', CASE)).vibration.z;
    const {context, page, log} = await open('/campaigns#' + c.id, width);
    await page.waitForSelector('#campaign_cams tbody tr');
    const rows = await page.$$eval('#campaign_cams tbody tr', (trs) => trs.map((tr) => [tr.dataset.kind, tr.dataset.cam, tr.cells[1].textContent]));
    assert.deepEqual(rows, [['perturbation', set.items[0].cam.id, 'perturbation (sine)'], ['perturbation', set.items[1].cam.id, 'perturbation (cosine)']]);
    assert.equal(await page.getAttribute('#campaign_cams tbody tr:first-child a.stl', 'href'), set.items[0].cam.links.stl);
    assert.equal(await page.getAttribute('#campaign_cams tbody tr:first-child a.threemf', 'href'), set.items[0].cam.links['3mf']);
    await assertNoHorizontalScroll(page, 'the campaign with its cams');

    // A typed z as the baseline run: the button waits for z, the run is posted as a vibration vector.
    await page.click('#add_run_box > summary');
    await page.check('input[name=run_source][value=z]');
    assert.equal(await page.isVisible('#run_file'), false);
    assert.equal(await page.isDisabled('#add_run'), true);
    assert.match(await page.textContent('#add_run_why'), /Type the measured z first/);
    await page.selectOption('#run_kind', 'baseline');
    await page.fill('#run_hhc', '');
    await page.fill('#run_z', z0.slice(0, 3).join(', '));
    await page.click('#add_run');
    await page.waitForSelector('#run_z.invalid');  // the service's answer beside the field: 16 entries expected
    assert.match(await page.textContent('#run_z + .msg'), /16/);
    await page.fill('#run_z', z0.join('\n'));
    await page.click('#add_run');
    await page.waitForFunction(() => document.querySelectorAll('#runs tbody tr').length === 1);
    const sent = postsTo(log, `/v1/campaigns/${c.id}/runs`).at(-1).postDataJSON();
    assert.deepEqual(sent.vibration.z, z0);
    assert.equal(sent.reduction, undefined);

    // The cam of the next run: a perturbation cam from the list, then a record with its air typed in.
    await page.click('#campaign_cams tbody tr:first-child button.use');
    assert.equal(await page.inputValue('#run_cam'), set.items[0].cam.id);
    await page.check('input[name=run_source][value=record]');
    assert.equal(await page.isVisible('#run_air_pressure'), true);
    await page.fill('#run_air_pressure', 'nine');
    await page.setInputFiles('#run_file', {name: 'run.csv', mimeType: 'text/csv', buffer: Buffer.from(recordCsv())});
    await page.click('#add_run');
    await page.waitForSelector('#run_air_pressure.invalid');
    await page.fill('#run_air_pressure', '95000');
    await page.fill('#run_air_temperature', '300');
    await page.click('#add_run');
    await page.waitForFunction(() => document.querySelectorAll('#runs tbody tr').length === 2);
    const withAir = postsTo(log, `/v1/campaigns/${c.id}/runs`).at(-1).postDataJSON();
    assert.deepEqual(withAir.reduction.air, {pressure_pa: 95000, temperature_k: 300});
    assert.equal(withAir.cam_id, set.items[0].cam.id);

    // After a reload the cams are still listed in order.
    await page.reload();
    await page.waitForSelector('body[data-ready=true]');
    await page.waitForSelector('#campaign_cams tbody tr');
    assert.deepEqual(await page.$$eval('#campaign_cams tbody tr', (trs) => trs.map((tr) => tr.dataset.cam)), set.items.map((i) => i.cam.id));
    await assertNoHorizontalScroll(page, 'the campaign after a reload');
    assert.deepEqual(await unnamedControls(page), []);
    assert.deepEqual(log.errors, []);
    await context.close();
  });

  // Issue 11: the campaign page's cam orders take a label and notes; a label over the limit is refused beside
  // its field and stores nothing; the stored cams carry what was typed (or, with none, what each cam is).
  test(`campaign page at ${width} px: cam orders with a label and notes`, async () => {
    const c = await post('/v1/campaigns', {name: `labels ${width}`, case: CASE, harmonics: [3]});
    for (const hhc of [[], [{harmonic: 3, sine_deg: 3}], [{harmonic: 3, cosine_deg: 3}]]) {
      await post(`/v1/campaigns/${c.id}/runs`, {kind: hhc.length ? 'perturbation' : 'baseline', hhc, vibration: {z: (await post('/v1/performance', {...CASE, hhc})).vibration.z}});
    }
    const camsOf = async () => (await request(svc.base, 'GET', '/v1/campaigns/' + c.id)).json.cams;
    const {context, page, log} = await open('/campaigns#' + c.id, width);
    await page.waitForSelector('#detail:not([hidden])');
    await page.fill('#pert_amplitudes', '2');
    await page.fill('#pert_label', 'é'.repeat(121));
    await page.click('#order_perturbation');
    await page.waitForSelector('#pert_label.invalid');
    const gap = await messageGap(page, '#pert_label');
    assertBeside(gap, 'the perturbation label');
    assert.match(gap.text, /120 characters/);
    assert.deepEqual(await camsOf(), [], 'a refused label stores nothing');
    await assertNoHorizontalScroll(page, 'the perturbation order with an error');
    await page.fill('#pert_label', `rig A, set 1 (${width} px)`);
    await page.fill('#pert_notes', 'printed 2 Dec\nshim 0.1 mm');
    await page.click('#order_perturbation');
    await page.waitForSelector('#perturbation_items:not([hidden])', {timeout: 120000});
    const sent = postsTo(log, `/v1/campaigns/${c.id}/perturbation-cams`).at(-1).postDataJSON();
    assert.equal(sent.label, `rig A, set 1 (${width} px)`);
    assert.equal(sent.notes, 'printed 2 Dec\nshim 0.1 mm');
    assert.deepEqual(await page.$$eval('#perturbation_items .cam-label-text', (e) => e.map((x) => x.textContent)),
                     [`rig A, set 1 (${width} px)`, `rig A, set 1 (${width} px)`]);
    for (const k of await camsOf()) {
      const cam = (await request(svc.base, 'GET', '/v1/cams/' + k.cam_id)).json;
      assert.equal(cam.label, `rig A, set 1 (${width} px)`);
      assert.equal(cam.notes, 'printed 2 Dec\nshim 0.1 mm');
    }
    // The next cam: identified, then ordered with its own label; with none typed, the sent body has none.
    await page.click('#identify');
    await page.waitForSelector('#identification:not([hidden])');
    await page.fill('#next_label', 'step 1');
    await page.click('#order_next');
    await page.waitForSelector('#next_cam:not([hidden])', {timeout: 60000});
    assert.match(await page.textContent('#next_cam_id'), /labelled “step 1”/);
    assert.equal(postsTo(log, `/v1/campaigns/${c.id}/identification`).at(-1).postDataJSON().label, 'step 1');
    // A confirmation set without a label: each cam says what it is.
    await page.fill('#conf_amplitudes', '1');
    await page.click('#order_confirmation');
    await page.waitForSelector('#confirmation_items:not([hidden])', {timeout: 120000});
    assert.equal(postsTo(log, `/v1/campaigns/${c.id}/confirmation-cams`).at(-1).postDataJSON().label, undefined);
    assert.match(await page.textContent('#confirmation_items .cam-label-text'), new RegExp(`^confirmation 3/Rev 1 deg at .* deg \\(campaign ${c.id}\\)$`));
    await assertNoHorizontalScroll(page, 'the campaign cams with labels');
    assert.deepEqual(await unnamedControls(page), []);
    assert.deepEqual(log.errors, []);
    await context.close();
  });

  // Issue 15 at both widths: a campaign set to the Kalman controller from the page, its convergence chart with
  // the predicted next run and its band (the service's own answer for the same runs), and simulated campaigns of
  // three strategies side by side (each row the service's job result for the body the page sent).
  test(`campaign page at ${width} px: the Kalman controller's next input and convergence chart; strategies side by side`, async () => {
    const c = await post('/v1/campaigns', {name: `loop ${width}`, case: CASE, harmonics: [3]});
    await post(`/v1/campaigns/${c.id}/runs`, {kind: 'baseline', hhc: [], vibration: {z: (await post('/v1/performance', CASE)).vibration.z}});
    const {context, page, log} = await open('/campaigns#' + c.id, width);
    await page.waitForSelector('#loop_plot svg');
    assert.equal(await page.$$eval('#loop_plot circle.loop-point[data-run]', (e) => e.length), 2, 'one measured run in each panel');
    assert.match(await page.textContent('#loop_current'), /batch/);
    await page.selectOption('#loop_identification', 'kalman');
    await page.fill('#loop_sd', '-1');
    await page.click('#loop_set');
    await page.waitForSelector('#loop_sd.invalid');  // the contract's range, beside the field
    await page.fill('#loop_sd', '0.0001');
    await page.click('#loop_set');
    await page.waitForFunction(() => /Kalman/.test(document.querySelector('#loop_current').textContent));
    const put = log.requests.filter((r) => r.method() === 'PUT').at(-1).postDataJSON();
    assert.deepEqual(put, {identification: 'kalman', start: 'model_matrix', update: 'deterministic', measurement_sd: 0.0001});
    assert.equal(await page.isDisabled('#identify'), false, 'the controller needs no perturbation runs');
    await page.click('#identify');
    await page.waitForFunction(() => /predicted J/.test(document.querySelector('#loop_next').textContent));
    const expected = await post(`/v1/campaigns/${c.id}/identification`, {});
    const next = expected.controller.next;
    const drawn = await page.$$eval('#loop_plot circle.loop-next[data-lo]', (e) => e.map((x) => [Number(x.dataset.j ?? x.dataset.v), Number(x.dataset.lo), Number(x.dataset.hi)]));
    assert.equal(drawn.length, 2, 'the predicted next run in both panels');
    const rel = (a, b) => Math.abs(a - b) <= 1e-9 * Math.abs(b);
    assert.ok(rel(drawn[0][0], next.predicted_j) && rel(drawn[0][2], next.predicted_j + next.predicted_j_sd), JSON.stringify([drawn, next]));
    assert.ok(rel(drawn[1][0], Math.sqrt(next.predicted_j)), 'V = sqrt(J)');
    assert.equal(await page.$$eval('#loop_plot polygon.loop-band', (e) => e.length), 2);
    assert.match(await page.textContent('#loop_next'), new RegExp(next.inputs[0].sine_deg.toFixed(2)));
    await assertNoHorizontalScroll(page, 'the convergence chart');

    // Simulated campaigns: fixed, rls and kalman (the default choice), three seeds.
    await page.fill('#sim_seeds', '3');
    await page.click('#simulate');
    await page.waitForFunction(() => document.querySelectorAll('#sim_table tbody tr').length === 3, null, {timeout: 120000});
    const bodies = postsTo(log, '/v1/campaign-simulations').map((r) => r.postDataJSON());
    assert.deepEqual(bodies.map((b) => b.controller.identification), ['fixed', 'rls', 'kalman']);
    assert.deepEqual(bodies[0].rig, {measurement_sd: 0.00067, cam_error_deg: 0.1});
    assert.deepEqual(bodies[0].plant, CASE);
    const kalman = await request(svc.base, 'POST', '/v1/campaign-simulations', {body: bodies[2]});
    const { json: job } = await (async () => {
      for (;;) {
        const j = await request(svc.base, 'GET', kalman.headers.get('location'));
        if (j.json.state !== 'queued' && j.json.state !== 'running') return j;
        await new Promise((ok) => setTimeout(ok, 100));
      }
    })();
    const m = job.result.monte_carlo;
    const row = await page.$$eval('#sim_table tbody tr[data-strategy=kalman] td', (tds) => tds.map((td) => td.textContent));
    const c90 = (v) => (v === null ? '—' : String(v));
    assert.equal(row[2], `${c90(m.median_cams['90'])}, ${c90(m.p90_cams['90'])}`);
    assert.equal(row[3], `${m.reached['90']} of ${m.finished}`);
    assert.equal(await page.$$eval('#sim_plot polyline[data-strategy]', (e) => e.length), 3);
    await assertNoHorizontalScroll(page, 'the simulated campaigns');
    assert.deepEqual(await unnamedControls(page), []);
    assert.deepEqual(log.errors, []);
    await context.close();
  });

  // Issue 14 item 8: the aerodynamics choice (its choices and limits the contract's), an aerofoil stored by
  // name, and blade 1's C_L against the table angle over the revolution on the static table's curve; a cam of
  // a table model reopens with its aerodynamics in the fields.
  test(`form at ${width} px: the aerodynamics choice and the lift loop on the static table`, async () => {
    const DS = S.DynamicStallOptions.properties;
    const name = `foil-${width}`;
    // One symmetric half table (Re 40 000, every 10 deg), linear in alpha between rows: C_L(5 deg) = 0.35,
    // C_L(15 deg) = 0.65, C_L(-5 deg) = -0.35 (mirrored).
    const cls = [0, 0.7, 0.6, 0.75, 0.9, 0.8, 0.6, 0.4, 0.2, 0, -0.2, -0.4, -0.6, -0.7, -0.7, -0.7, -0.7, -0.6, 0];
    const rows = cls.map((cl, i) => `${10 * i},${cl},${(0.02 + 1.8 * Math.sin(Math.PI * i / 18) ** 2).toFixed(4)}`);
    await post('/v1/aerofoils', {name, format: 'csv', reynolds: 40000, text: 'alpha_deg,cl,cd\n' + rows.join('\n') + '\n'});
    const {context, page, log} = await open('/', width);
    const options = (sel) => page.$$eval(`${sel} option`, (o) => o.map((x) => x.value));
    const aeroEnum = S.ModelOptions.properties.aerodynamics.enum;
    assert.deepEqual(await options('#aero_model'), ['attached', 'quasi_steady_table', 'dynamic_stall', 'vortex'].filter((v) => aeroEnum.includes(v)));
    assert.deepEqual(await options('#ds_formulation'), DS.formulation.enum);
    assert.deepEqual(await options('#ds_f_st'), DS.f_st.enum);
    assert.equal(await page.inputValue('#ds_f_st'), DS.f_st.default);
    assert.equal(await page.isVisible('#aerofoil'), false, 'the attached model reads no table');
    await page.waitForSelector(`#aerofoil option[value="${name}"]`, {state: 'attached'});
    await page.selectOption('#aero_model', 'dynamic_stall');
    assert.equal(await page.isVisible('#ds_T_f0'), true);
    assert.equal(await page.getAttribute('#ds_T_f0', 'placeholder'), `${DS.T_f0.default} (default)`);
    assert.match(await page.textContent('#ds_T_f0-hint'), new RegExp(`0 < x ≤ ${DS.T_f0.maximum}`));
    await assertNoHorizontalScroll(page, 'the aerodynamics fields');
    // Not a number, and over the contract's maximum: each an error beside its field, nothing evaluated.
    await page.fill('#ds_T_f0', 'three');
    await page.fill('#ds_T_p', String(DS.T_p.maximum * 2));
    await page.click('#predict');
    await page.waitForSelector('#ds_T_f0.invalid');
    assertBeside(await messageGap(page, '#ds_T_f0'), 'T_f0');
    assertBeside(await messageGap(page, '#ds_T_p'), 'T_p');
    assert.equal(postsTo(log, '/v1/performance').length, 0);
    await page.fill('#ds_T_f0', '4');
    await page.fill('#ds_T_p', '');
    await page.selectOption('#ds_formulation', 'oye');
    await page.selectOption('#aerofoil', name);
    await predictOnPage(page);
    const perf = postsTo(log, '/v1/performance');
    const sent = perf.at(-1).postDataJSON();
    assert.equal(sent.model.aerodynamics, 'dynamic_stall');
    assert.deepEqual(sent.model.dynamic_stall, {formulation: 'oye', f_st: DS.f_st.default, T_f0: 4, T_p: DS.T_p.default, T_V0: DS.T_V0.default, T_VL: DS.T_VL.default});
    assert.equal(sent.rotor.aerofoil, name);
    const withHhc = await (await perf.at(-1).response()).json();
    const blade = withHhc.time_history.blade;
    // The static curve: the service's table lookup of the same aerofoil at the revolution's mean Re.
    const lookup = postsTo(log, '/v1/aerofoil-responses').at(-1);
    const asked = lookup.postDataJSON();
    assert.equal(asked.aerofoil, name);
    assert.equal(asked.aerodynamics, 'quasi_steady_table');
    const meanRe = blade.reynolds.reduce((a, b) => a + b, 0) / blade.reynolds.length;
    assert.ok(Math.abs(asked.reynolds - meanRe) <= 1e-9 * meanRe, `${asked.reynolds} vs ${meanRe}`);
    assert.ok(asked.time_series.alpha_deg[0] <= Math.min(...blade.alpha_table_deg) &&
              asked.time_series.alpha_deg.at(-1) >= Math.max(...blade.alpha_table_deg), 'the curve spans the loop');
    const staticCurve = (await (await lookup.response()).json()).series;
    let checked = 0;
    for (const [a, cl] of [[5, 0.35], [15, 0.65], [-5, -0.35]]) {
      const k = staticCurve.alpha_deg.findIndex((x) => Math.abs(x - a) < 1e-9);
      if (k < 0) continue;
      assert.ok(Math.abs(staticCurve.cl[k] - cl) < 1e-9, `static C_L(${a}) = ${staticCurve.cl[k]}, the table gives ${cl}`);
      ++checked;
    }
    assert.ok(checked >= 2, `${checked} of the table's known points lie on the curve's span`);
    // The plot: the static curve and one closed loop per series, every sample drawn.
    assert.equal(await page.isVisible('#lift_plot'), true);
    const lines = await page.$$eval('#lift_plot polyline', (ps) => ps.map((p) => [p.dataset.series, Number(p.dataset.points), p.getAttribute('points').split(' ').length]));
    assert.deepEqual(lines, [['static', staticCurve.cl.length, staticCurve.cl.length], ['baseline', blade.cl.length, blade.cl.length + 1],
                             ['with HHC', blade.cl.length, blade.cl.length + 1]]);
    assert.match(await page.textContent('#lift_note'), /the mean over the revolution/);
    assert.match(await page.textContent('#lift_note'), /separated \(f < 0\.7\) over \d+ %/);
    await assertNoHorizontalScroll(page, 'the lift loop');
    // Ordered and reopened: the aerodynamics are back in their fields, nothing left over as extras.
    await page.click('#order');
    await page.waitForFunction(() => document.querySelector('#ordered').dataset.cam, null, {timeout: 60000});
    const id = await page.getAttribute('#ordered', 'data-cam');
    await page.selectOption('#aero_model', 'attached');
    await page.waitForSelector(`#cam_list tr[data-id="${id}"]`);
    await page.click(`#cam_list tr[data-id="${id}"] button.reopen`);
    assert.equal(await page.inputValue('#aero_model'), 'dynamic_stall');
    assert.equal(await page.inputValue('#ds_formulation'), 'oye');
    assert.equal(await page.inputValue('#aerofoil'), name);
    assert.equal(await page.inputValue('#ds_T_f0'), '4');
    assert.equal(await page.isHidden('#extras'), true, await page.textContent('#extras_text'));
    assert.equal(await page.getAttribute('#ordered', 'data-cam'), id, 'the form holds the cam\'s inputs');
    assert.deepEqual(await unnamedControls(page), []);
    assert.deepEqual(log.errors, []);
    await context.close();
  });

  test(`form at ${width} px: air pressure and temperature are inputs of the request`, async () => {
    const {context, page, log} = await open('/', width);
    const air = S.Air.properties;
    assert.equal(await page.getAttribute('#air_pressure_pa', 'placeholder'), `${air.pressure_pa.default} (default)`);
    await page.fill('#air_pressure_pa', '90000');
    await page.fill('#air_temperature_k', '310');
    await predictOnPage(page);
    const sent = postsTo(log, '/v1/cam-previews').at(-1).postDataJSON();
    assert.deepEqual(sent.air, {pressure_pa: 90000, temperature_k: 310});
    await page.fill('#air_temperature_k', '1000');
    await page.click('#predict');
    await page.waitForSelector('#air_temperature_k.invalid');
    await assertNoHorizontalScroll(page, 'the form with its air');
    assert.deepEqual(log.errors, []);
    await context.close();
  });
}

// ---------- issue 13: the cam section's pitch-pin and groove loads, at 1280 px and at 390 px ----------

for (const width of WIDTHS) {
  test(`form at ${width} px: the cam section plots M_pin and the groove contact force, and links the loads plot`, async () => {
    const {context, page, log} = await open('/', width);
    await page.fill('#rpm', '600');
    await page.fill('#amplitude_deg', '40');
    await page.click('#predict');
    await page.waitForSelector('#pin_loads svg polyline[data-series="contact force"]', {timeout: 60000});
    // The plot is the preview's manifest loads: one point per azimuth sample in each panel.
    const preview = (await request(svc.base, 'POST', '/v1/cam-previews', {body: postsTo(log, '/v1/cam-previews')[0].postDataJSON()})).json;
    const loads = preview.manifest.loads;
    const points = await page.$$eval('#pin_loads svg polyline', (ls) => ls.map((l) => [l.dataset.series, l.getAttribute('points').trim().split(/\s+/).length]));
    assert.deepEqual(points, [['M_pin', loads.per_azimuth.azimuth_deg.length], ['contact force', loads.per_azimuth.azimuth_deg.length]]);
    // The highest point of the contact-force line is at the manifest's peak azimuth (the x scale is 0..360).
    const peakAt = await page.$eval('#pin_loads svg polyline[data-series="contact force"]', (l) => {
      const pts = l.getAttribute('points').trim().split(/\s+/).map((p) => p.split(',').map(Number));
      const xs = pts.map((p) => p[0]), x0 = Math.min(...xs), x1 = Math.max(...xs);
      const top = pts.reduce((a, b) => (b[1] < a[1] ? b : a));
      return (360 * (top[0] - x0)) / (x1 - x0) * (pts.length - 1) / pts.length;
    });
    assert.ok(Math.abs(peakAt - loads.peak.contact_force_azimuth_deg) < 1.5, `peak drawn at ${peakAt} deg, manifest ${loads.peak.contact_force_azimuth_deg}`);
    const note = await page.textContent('#pin_loads_note');
    assert.match(note, new RegExp(`Peak M_pin ${sig(loads.peak.m_pin_n_m)} N m at ${loads.peak.m_pin_azimuth_deg.toFixed(0)} deg`));
    assert.match(note, new RegExp(`contact pressure ${sig(loads.peak.contact_pressure_mpa)} MPa \\(outer wall; allowable 40 MPa\\)`));
    assert.match(note, /no wall change/);
    const box = await page.$eval('#pin_loads svg', (s) => s.getBoundingClientRect().width);
    assert.ok(box <= width, `the loads plot is ${box} px wide`);
    await assertNoHorizontalScroll(page, 'the cam section with its loads');
    // Ordered: the cam's loads plot is linked, and it is the service's SVG.
    await page.click('#order');
    await page.waitForSelector('#ordered[data-cam]', {timeout: 60000});
    const id = await page.getAttribute('#ordered', 'data-cam');
    assert.equal(await page.getAttribute('#dl_loads', 'href'), `/v1/cams/${id}/loads.svg`);
    assert.equal(await page.isVisible('#dl_loads'), true);
    const svg = await page.evaluate(async (u) => (await fetch(u)).text(), `/v1/cams/${id}/loads.svg`);
    assert.match(svg, /^<svg[^>]*>\n<title>Pitch-pin and groove loads over the revolution/);
    assert.deepEqual(log.errors, []);
    await context.close();
  });
}
