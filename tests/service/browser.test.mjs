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

test('the campaign page lists a campaign, shows its runs and matrices, and orders the next cam', async () => {
  const post = async (url, body) => {
    const r = await request(svc.base, 'POST', url, {body});
    assert.ok(r.status < 300, r.text);
    return r.json;
  };
  const CASE = {operating_point: {rpm: 600, pitch: {amplitude_deg: 40}}};
  const c = await post('/v1/campaigns', {name: 'browser campaign', case: CASE});
  for (const [kind, hhc] of [['baseline', []], ['perturbation', [{harmonic: 3, sine_deg: 3}]], ['perturbation', [{harmonic: 3, cosine_deg: 3}]]]) {
    const z = (await post('/v1/performance', {...CASE, hhc})).vibration.z;
    await post(`/v1/campaigns/${c.id}/runs`, {kind, hhc, vibration: {z}});
  }
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(svc.base + '/campaigns');
  await page.waitForSelector(`#campaign_list tr[data-id="${c.id}"]`);
  await page.click(`#campaign_list tr[data-id="${c.id}"] a`);
  await page.waitForSelector('#detail:not([hidden])');
  assert.equal(await page.$$eval('#runs tbody tr', (rows) => rows.length), 3);
  assert.ok(await svgHasContent(page, '#bars') >= 6, 'measured vs model bars drawn');
  // A run from a CSV record, reduced by the service.
  const rows = ['time,fx,fy,mz,pulse'];
  for (let i = 0; i < 2000; ++i) {
    const t = i / 2000, psi = 2 * Math.PI * 10 * t;
    rows.push(`${t},${-0.1 - 0.05 * Math.cos(4 * psi)},${0.56 - 0.06 * Math.sin(4 * psi)},0.047,${(psi % (2 * Math.PI)) < 0.2 ? 1 : 0}`);
  }
  await page.click('#add_run_box summary');
  await page.selectOption('#run_kind', 'other');
  await page.fill('#run_hhc', '');
  await page.setInputFiles('#run_file', {name: 'run.csv', mimeType: 'text/csv', buffer: Buffer.from(rows.join('\n') + '\n')});
  await page.click('#add_run');
  await page.waitForFunction(() => document.querySelectorAll('#runs tbody tr').length === 4, null, {timeout: 20000});
  assert.match(await page.textContent('#runs tbody tr:last-child'), /other \(record\)/);
  await page.click('#identify');
  await page.waitForSelector('#identification:not([hidden])');
  assert.match(await page.textContent('#matrix'), /3s identified/);
  assert.match(await page.textContent('#matrix'), /3c model/);
  await page.click('#order_next');
  await page.waitForSelector('#next_cam:not([hidden])', {timeout: 60000});
  assert.match(await page.textContent('#next_cam_id'), /[0-9A-Z]{26}/);
  assert.equal(await page.textContent('#banner'), '');
  assert.deepEqual(errors, []);
  await page.close();
});
