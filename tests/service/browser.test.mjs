// The web form in real Chromium (Debian's /usr/bin/chromium, driven by playwright-core): order an HHC
// cam end to end, with the HHC inputs found by an optimisation; check the plots render and the STL downloads.
import {test, before, after} from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import {chromium} from 'playwright-core';
import {startService, tempDir, request} from './lib/harness.mjs';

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
  await page.fill('#rpm', '-3');
  await page.click('#predict');
  await page.waitForSelector('#rpm.invalid');
  assert.match(await page.textContent('#rpm + .msg'), /between/);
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
  await page.waitForSelector('#ordered:not([hidden])', {timeout: 60000});
  const id = (await page.textContent('#ordered_id')).match(/[0-9A-Z]{26}/)[0];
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
  assert.ok(await page.evaluate(() => { $('identify').click(); return $('identify').disabled && $('order_next').disabled; }));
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

  // Problems land in the banner with their pointer: no perturbation runs yet, an amplitude out of range.
  await page.click('#identify');
  await page.waitForSelector('#banner:not([hidden])');
  assert.match(await page.textContent('#banner'), /\(\/runs\)$/);
  assert.equal(await page.isDisabled('#identify'), false);
  await page.fill('#pert_amplitudes', '2, 45');
  await page.click('#order_perturbation');
  await page.waitForFunction(() => /amplitudes_deg\/1/.test(document.querySelector('#banner').textContent));
  await page.fill('#pert_amplitudes', '2, x');
  await page.click('#order_perturbation');
  await page.waitForFunction(() => /"x" is not a number/.test(document.querySelector('#banner').textContent));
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

  // A malformed line: the banner names the file and line, and nothing is sent.
  const lines = calibrationCsv(smoothTable()).split('\n');
  lines[4] = '30,abc,-4.5';  // line 5 of the file
  await page.fill('#cal_name', 'rig-broken');
  await page.setInputFiles('#cal_file_fx', {name: 'broken.csv', mimeType: 'text/csv', buffer: Buffer.from(lines.join('\n'))});
  await page.setInputFiles('#cal_file_fy', []);
  await page.waitForSelector('#cal_info_fx.bad');
  await page.click('#cal_create');
  await page.waitForSelector('#banner:not([hidden])');
  assert.match(await bannerText(), /broken\.csv\), line 5: magnitude "abc" is not a number/);
  await page.setInputFiles('#cal_file_fx', {name: 'header.csv', mimeType: 'text/csv', buffer: Buffer.from('f,mag,phase\n0,1,0\n10,1,0\n')});
  await page.click('#cal_create');
  await page.waitForFunction(() => /line 1: the header line/.test(document.querySelector('#banner').textContent));
  assert.equal((await request(svc.base, 'GET', '/v1/calibrations/rig-broken')).status, 404);

  // A name taken: the service's 409 in the banner with its pointer; the stored one is unchanged.
  await page.fill('#cal_name', 'rig-smooth');
  await page.setInputFiles('#cal_file_fx', csvFile('fx.csv', resonantTable()));
  await page.click('#cal_create');
  await page.waitForFunction(() => /\(\/name\)$/.test(document.querySelector('#banner').textContent));
  assert.match(await bannerText(), /'rig-smooth' is stored already.*\(\/name\)$/);
  assert.ok(await page.$eval('#cal_name', (e) => e.classList.contains('invalid')));
  assert.deepEqual((await request(svc.base, 'GET', '/v1/calibrations/rig-smooth')).json.axes, stored.json.axes);
  // A name the service refuses: 422 with its pointer.
  await page.fill('#cal_name', 'bad name');
  await page.click('#cal_create');
  await page.waitForFunction(() => /\(\/name\)$/.test(document.querySelector('#banner').textContent) &&
                                   !document.querySelector('#cal_create').disabled);
  assert.match(await bannerText(), /got "bad name" \(\/name\)$/);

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

  // A tare file without an mz column: the banner names the file and the line, and nothing is posted.
  await page.click('#add_run_box summary');
  await page.selectOption('#run_kind', 'other');
  await page.fill('#run_hhc', '');
  await page.setInputFiles('#run_file', csv('run.csv', rows.join('\n') + '\n'));
  await page.setInputFiles('#tare_before_file', csv('bad-tare.csv', 'time,fx,fy\n0,0,0\n'));
  await page.waitForSelector('#tare_before_info.bad');
  await page.click('#add_run');
  await page.waitForFunction(() => /bad-tare\.csv\), line 1: .*lacks mz/.test(document.querySelector('#banner').textContent));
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
  assert.ok(await page.evaluate(() => { $('order_confirmation').click(); return $('order_confirmation').disabled; }));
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

  // A problem lands in the banner: an amplitude out of range names its index.
  await page.fill('#conf_amplitudes', '1, 45');
  await page.click('#order_confirmation');
  await page.waitForFunction(() => /amplitudes_deg\/1/.test(document.querySelector('#banner').textContent));
  assert.equal(await page.isDisabled('#order_confirmation'), false);
  assert.deepEqual(errors, []);
  await page.screenshot({path: tempDir('cyclo-shot-') + '/confirmation.png', fullPage: true});
  await page.close();
});
