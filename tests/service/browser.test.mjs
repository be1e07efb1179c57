// The web form in real Chromium (Debian's /usr/bin/chromium, driven by playwright-core): order an HHC
// cam end to end, with the HHC inputs found by an optimisation; check the plots render and the STL downloads.
import {test, before, after} from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import {chromium} from 'playwright-core';
import {startService, tempDir, request} from './lib/harness.mjs';

const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
let svc, browser;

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
  const post = async (url, body) => {
    const r = await request(svc.base, 'POST', url, {body});
    assert.ok(r.status < 300, r.text);
    return r.json;
  };
  const CASE = {operating_point: {rpm: 600, pitch: {amplitude_deg: 40}}};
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
  const post = async (url, body) => {
    const r = await request(svc.base, 'POST', url, {body});
    assert.ok(r.status < 300, r.text);
    return r.json;
  };
  const CASE = {operating_point: {rpm: 600, pitch: {amplitude_deg: 40}}};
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
