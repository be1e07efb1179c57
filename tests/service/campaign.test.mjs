// A stored campaign end to end over HTTP (thesis 8.4.4): create it, order the perturbation cams, add a
// baseline and four perturbation runs (measured vibration posted directly, or a raw force record the
// service reduces), identify the sensitivity matrix, order the single-step cam and download it.
// Every body is validated against the contract; bad requests store nothing.
import {test, before, after} from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {execFileSync} from 'node:child_process';
import {startService, request, assertContract, tempDir, readZip, BIN} from './lib/harness.mjs';

let svc;
before(async () => { svc = await startService(); });
after(async () => { await svc.stop(); });

const call = (m, u, o) => request(svc.base, m, u, o);
const CASE = {operating_point: {rpm: 600, pitch: {amplitude_deg: 40}}};

async function modelZ(hhc) {
  const r = await call('POST', '/v1/performance', {body: {...CASE, hhc}});
  assert.equal(r.status, 200, r.text);
  return r.json.vibration;
}

// A record at 600 RPM (10 rev/s, 2 kHz, 1 s) with a once-per-revolution pulse, whose forces carry the
// given harmonics of psi on fx and fy: comps[k] = {axis, n, sine, cosine} in newtons.
function record(comps) {
  const time = [], fx = [], fy = [], mz = [], pulse = [];
  for (let i = 0; i < 2000; ++i) {
    const t = i / 2000, psi = 2 * Math.PI * 10 * t;
    let x = -0.1, y = 0.56;
    for (const c of comps) {
      const f = c.sine * Math.sin(c.n * psi) + c.cosine * Math.cos(c.n * psi);
      if (c.axis === 'fx') x += f; else y += f;
    }
    time.push(t); fx.push(x); fy.push(y); mz.push(0.047);
    pulse.push((psi % (2 * Math.PI)) < 0.2 ? 1 : 0);
  }
  return {units: {time: 's', force: 'N', torque: 'N m'}, time, fx, fy, mz, pulse};
}

// The reduction is linear in the force harmonics: reduce one unit component at a time to learn the map
// from force components to z, then build the record whose reduced z is a given vector.
let basis;
async function recordFor(z) {
  if (!basis) {
    basis = [];
    for (const n of [4, 8, 12, 16]) for (const axis of ['fx', 'fy']) for (const part of ['sine', 'cosine']) {
      const comp = {axis, n, sine: part === 'sine' ? 1 : 0, cosine: part === 'cosine' ? 1 : 0};
      const zero = await call('POST', '/v1/reductions', {body: {record: record([])}});
      const one = await call('POST', '/v1/reductions', {body: {record: record([comp])}});
      assert.equal(one.status, 200, one.text);
      basis.push({comp, dz: one.json.vibration.z.map((v, i) => v - zero.json.vibration.z[i]), z0: zero.json.vibration.z});
    }
  }
  // Solve sum_k a_k dz_k = z - z0 (Gaussian elimination with partial pivoting).
  const m = z.length, A = z.map((_, i) => [...basis.map((b) => b.dz[i]), z[i] - basis[0].z0[i]]);
  for (let c = 0; c < m; ++c) {
    let p = c;
    for (let r = c + 1; r < m; ++r) if (Math.abs(A[r][c]) > Math.abs(A[p][c])) p = r;
    [A[c], A[p]] = [A[p], A[c]];
    for (let r = 0; r < m; ++r) if (r !== c) {
      const f = A[r][c] / A[c][c];
      for (let k = c; k <= m; ++k) A[r][k] -= f * A[c][k];
    }
  }
  const a = A.map((row, i) => row[m] / row[i]);
  return record(basis.map((b, k) => ({...b.comp, sine: b.comp.sine * a[k], cosine: b.comp.cosine * a[k]})));
}

const relDiff = (A, B) => {
  let d = 0, n = 0;
  A.forEach((row, i) => row.forEach((v, k) => { d += (v - B[i][k]) ** 2; n += B[i][k] ** 2; }));
  return Math.sqrt(d / n);
};

async function newCampaign(name = 'rig 600 RPM') {
  const r = await call('POST', '/v1/campaigns', {body: {name, case: CASE, harmonics: [3]}});
  assert.equal(r.status, 201, r.text);
  assertContract('POST', '/v1/campaigns', r);
  assert.equal(r.headers.get('location'), '/v1/campaigns/' + r.json.id);
  return r.json;
}

async function addRun(id, body, status = 201) {
  const r = await call('POST', `/v1/campaigns/${id}/runs`, {body});
  assert.equal(r.status, status, r.text);
  assertContract('POST', '/v1/campaigns/{id}/runs', r);
  if (status === 201) assert.equal(r.headers.get('location'), `/v1/campaigns/${id}/runs/${r.json.id}`);
  return r;
}

test('a campaign: perturbation cams, baseline and four perturbation runs, identification, the next cam', async () => {
  const c = await newCampaign();
  assert.deepEqual(c.harmonics, [3]);
  assert.equal(c.run_count, 0);

  const l = await call('GET', '/v1/campaigns?limit=5');
  assert.equal(l.status, 200);
  assertContract('GET', '/v1/campaigns', l);
  assert.ok(l.json.items.some((x) => x.id === c.id));

  // Sine and cosine cams at 3 and 6 degrees, in one request.
  const p = await call('POST', `/v1/campaigns/${c.id}/perturbation-cams`, {body: {harmonic: 3, amplitudes_deg: [3, 6], cam: {bearing_od_mm: 10}}});
  assert.equal(p.status, 201, p.text);
  assertContract('POST', '/v1/campaigns/{id}/perturbation-cams', p);
  assert.equal(p.json.items.length, 4);
  assert.deepEqual(p.json.items.map((i) => [i.component, i.amplitude_deg]), [['sine', 3], ['cosine', 3], ['sine', 6], ['cosine', 6]]);
  assert.ok(Math.abs(p.json.items[1].hhc[0].cosine_deg - 3) < 1e-12 && Math.abs(p.json.items[1].hhc[0].sine_deg) < 1e-12);
  for (const i of p.json.items) {
    const g = await call('GET', '/v1/cams/' + i.cam.id);
    assert.equal(g.status, 200);
  }

  // Baseline from a raw record (reduced by the service), two perturbations posted as vibration, two as records.
  const z0 = (await modelZ([])).z;
  const b = await addRun(c.id, {kind: 'baseline', hhc: [], reduction: {record: await recordFor(z0)}});
  assert.equal(b.json.reduced, true);
  assert.equal(b.json.measured.source, 'measured');
  const br = await call('GET', `/v1/campaigns/${c.id}/runs/${b.json.id}`);
  assert.equal(br.status, 200, br.text);
  assertContract('GET', '/v1/campaigns/{id}/runs/{run_id}', br);
  assert.equal(br.json.reduction.revolutions, 8);
  assert.deepEqual(br.json.reduction.vibration, b.json.measured);
  for (let i = 0; i < z0.length; ++i) assert.ok(Math.abs(b.json.measured.z[i] - z0[i]) < 1e-6 + 1e-4 * Math.abs(z0[i]), `z[${i}]`);
  for (const [k, item] of p.json.items.entries()) {
    const hhc = [{harmonic: 3, sine_deg: item.hhc[0].sine_deg, cosine_deg: item.hhc[0].cosine_deg}];
    const z = (await modelZ(hhc)).z;
    const body = k < 2 ? {kind: 'perturbation', hhc, cam_id: item.cam.id, vibration: {z}}
                       : {kind: 'perturbation', hhc, cam_id: item.cam.id, reduction: {record: await recordFor(z)}};
    const r = await addRun(c.id, body);
    assert.equal(r.json.cam_id, item.cam.id);
    assert.equal(r.json.reduced, k >= 2);
    assert.equal(r.json.model.labels.length, z.length);
  }

  const g = await call('GET', '/v1/campaigns/' + c.id);
  assert.equal(g.status, 200, g.text);
  assertContract('GET', '/v1/campaigns/{id}', g);
  assert.equal(g.json.run_count, 5);
  assert.deepEqual(g.json.runs.map((r) => r.kind), ['baseline', 'perturbation', 'perturbation', 'perturbation', 'perturbation']);
  for (const r of g.json.runs) {
    for (let i = 0; i < 4; ++i) assert.ok(Math.abs(r.measured.z[i] - r.model.z[i]) < 1e-5, 'measured vs model 4/Rev');
  }

  // Identify only, then identify and order the single-step cam.
  const id = await call('POST', `/v1/campaigns/${c.id}/identification`, {body: {}});
  assert.equal(id.status, 200, id.text);
  assertContract('POST', '/v1/campaigns/{id}/identification', id);
  assert.equal(id.json.baseline_run, b.json.id);
  assert.equal(id.json.perturbation_runs.length, 4);
  assert.equal(id.json.identification.fit.runs, 4);
  assert.ok(id.json.identification.model.relative_difference < 0.1, String(id.json.identification.model.relative_difference));
  assert.ok(relDiff(id.json.identification.matrix, id.json.identification.model.matrix) < 0.1);
  assert.equal(id.json.cam, undefined);

  const o = await call('POST', `/v1/campaigns/${c.id}/identification`, {body: {order_cam: true, cam: {bearing_od_mm: 10}}});
  assert.equal(o.status, 200, o.text);
  assertContract('POST', '/v1/campaigns/{id}/identification', o);
  assert.ok(o.json.cam.id);
  const cam = await call('GET', o.json.cam.links.self);
  assert.equal(cam.status, 200);
  assertContract('GET', '/v1/cams/{id}', cam);
  const stl = await call('GET', o.json.cam.links.stl);
  assert.equal(stl.status, 200);
  assertContract('GET', '/v1/cams/{id}/cam.stl', stl);
  assert.equal(stl.bytes.length, 84 + 50 * stl.bytes.readUInt32LE(80));

  // The optimum run goes into the campaign too.
  const step = o.json.identification.single_step.inputs.map((h) => ({harmonic: h.harmonic, sine_deg: h.sine_deg, cosine_deg: h.cosine_deg}));
  const opt = await addRun(c.id, {kind: 'optimum', hhc: step, cam_id: o.json.cam.id, vibration: await modelZ(step)});
  assert.ok(opt.json.measured.j < 0.5 * b.json.measured.j, 'the single step reduces J');

  // Confirmation (8.4.4): cams at constant phase on either side of the optimum amplitude; their runs bracket it.
  const [{harmonic, amplitude_deg: a, phase_deg: phase}] = o.json.identification.single_step.inputs;
  const amplitudes = [0.5, 1, 1.5].map((f) => Number((f * a).toFixed(3)));
  const cc = await call('POST', `/v1/campaigns/${c.id}/confirmation-cams`,
                        {body: {harmonic, phase_deg: phase, amplitudes_deg: amplitudes, cam: {bearing_od_mm: 10}}});
  assert.equal(cc.status, 201, cc.text);
  assertContract('POST', '/v1/campaigns/{id}/confirmation-cams', cc);
  assert.equal(cc.json.items.length, 3);
  const js = [];
  for (const [k, item] of cc.json.items.entries()) {
    assert.ok(Math.abs(item.hhc[0].amplitude_deg - amplitudes[k]) < 1e-9 && Math.abs(item.hhc[0].phase_deg - phase) < 1e-9, JSON.stringify(item.hhc));
    const hhc = [{harmonic, amplitude_deg: amplitudes[k], phase_deg: phase}];
    js.push((await addRun(c.id, {kind: 'other', hhc, cam_id: item.cam.id, vibration: await modelZ(hhc)})).json.measured.j);
  }
  assert.ok(js[1] < js[0] && js[1] < js[2], `J at 0.5, 1, 1.5 of the optimum amplitude: ${js}`);
  const noPhase = await call('POST', `/v1/campaigns/${c.id}/confirmation-cams`, {body: {harmonic, amplitudes_deg: [1]}});
  assert.equal(noPhase.status, 422);
  assertContract('POST', '/v1/campaigns/{id}/confirmation-cams', noPhase);
  assert.equal(noPhase.json.pointer, '/phase_deg');

  // Issue 11 item 5: every cam ordered from the campaign is listed with it, in order, with its kind and inputs
  // (the perturbation set, the single step, the confirmation set); a refused set adds nothing.
  const listed = await call('GET', '/v1/campaigns/' + c.id);
  assertContract('GET', '/v1/campaigns/{id}', listed);
  const cams = listed.json.cams;
  assert.deepEqual(cams.map((k) => k.kind), ['perturbation', 'perturbation', 'perturbation', 'perturbation', 'single_step',
                                             'confirmation', 'confirmation', 'confirmation']);
  assert.deepEqual(cams.map((k) => k.position), [0, 1, 2, 3, 4, 5, 6, 7]);
  assert.deepEqual(cams.map((k) => k.cam_id), [...p.json.items.map((i) => i.cam.id), o.json.cam.id, ...cc.json.items.map((i) => i.cam.id)]);
  assert.deepEqual(cams.slice(0, 4).map((k) => [k.component, k.amplitude_deg]), [['sine', 3], ['cosine', 3], ['sine', 6], ['cosine', 6]]);
  assert.ok(Math.abs(cams[4].hhc[0].amplitude_deg - a) < 1e-9, JSON.stringify(cams[4].hhc));
  assert.deepEqual(cams.slice(5).map((k) => k.amplitude_deg), amplitudes);
  assert.ok(cams.slice(5).every((k) => Math.abs(k.phase_deg - phase) < 1e-12));
  assert.ok(cams.every((k) => k.stored && k.links.stl === `/v1/cams/${k.cam_id}/cam.stl`));
  // Each cam of a set has its 3MF, stamped with its own id.
  assert.ok(cams.every((k) => k.links['3mf'] === `/v1/cams/${k.cam_id}/cam.3mf`));
  assert.ok(cc.json.items.every((i) => i.cam.links['3mf'] === `/v1/cams/${i.cam.id}/cam.3mf` && i.cam.manifest.files['3mf'] === 'cam.3mf'));
  const threemf = await call('GET', cc.json.items[0].cam.links['3mf']);
  assert.equal(threemf.status, 200);
  assertContract('GET', '/v1/cams/{id}/cam.3mf', threemf);
  const model = readZip(threemf.bytes).get('3D/3dmodel.model').toString('utf8');
  assert.ok(model.includes(`request_id=${cc.json.items[0].cam.id}`));
  const setStl = (await call('GET', cc.json.items[0].cam.links.stl)).bytes;
  assert.equal((model.match(/<triangle\s/g) || []).length, setStl.readUInt32LE(80));
});

// Issue 11: a campaign's cam orders (perturbation and confirmation sets, the single step) take a label and notes,
// checked as POST /v1/cams checks them (<= 120 code points, <= 4000), stored with every cam of the order; an
// order without a label labels each cam with what it is. A refused label stores nothing.
test('campaign cam orders carry a label and notes; without one each cam says what it is', async () => {
  const c = await newCampaign('labels');
  const pc = `/v1/campaigns/${c.id}/perturbation-cams`;
  const camOf = async (id) => {
    const r = await call('GET', `/v1/cams/${id}`);
    assert.equal(r.status, 200, r.text);
    assertContract('GET', '/v1/cams/{id}', r);
    return r.json;
  };
  const p = await call('POST', pc, {body: {harmonic: 3, amplitudes_deg: [2], cam: {bearing_od_mm: 10}, label: 'rig A, set 1 ✓', notes: 'printed 2 Dec\nshim 0.1 mm'}});
  assert.equal(p.status, 201, p.text);
  assertContract('POST', '/v1/campaigns/{id}/perturbation-cams', p);
  assert.equal(p.json.items.length, 2);
  for (const item of p.json.items) {
    assert.equal(item.cam.label, 'rig A, set 1 ✓');
    assert.equal(item.cam.notes, 'printed 2 Dec\nshim 0.1 mm');
    const stored = await camOf(item.cam.id);
    assert.equal(stored.label, 'rig A, set 1 ✓');
    assert.equal(stored.notes, 'printed 2 Dec\nshim 0.1 mm');
    // The label is not part of the cut request (as for POST /v1/cams).
    assert.equal(stored.manifest.inputs.request.label, undefined);
  }
  const d = await call('POST', pc, {body: {harmonic: 3, amplitudes_deg: [2.5]}});
  assert.equal(d.status, 201, d.text);
  assert.deepEqual(d.json.items.map((i) => i.cam.label),
                   [`perturbation 3/Rev sine 2.5 deg (campaign ${c.id})`, `perturbation 3/Rev cosine 2.5 deg (campaign ${c.id})`]);
  assert.deepEqual(d.json.items.map((i) => i.cam.notes), [null, null]);

  // The limits of POST /v1/cams: 120 code points (4-byte characters count once), 4000 for the notes.
  const stored = async () => Number((await call('GET', '/metrics')).text.match(/^cyclo_cams_stored (\d+)$/m)[1]);
  const camsListed = async () => (await call('GET', '/v1/campaigns/' + c.id)).json.cams.length;
  const before = [await stored(), await camsListed()];
  for (const [body, pointer] of [[{label: '𝜃'.repeat(121)}, '/label'], [{notes: 'n'.repeat(4001)}, '/notes'],
                                 [{label: 'bell\u0007'}, '/label'], [{label: 7}, '/label']]) {
    const r = await call('POST', pc, {body: {harmonic: 3, amplitudes_deg: [2], ...body}});
    assert.equal(r.status, 422, r.text);
    assertContract('POST', '/v1/campaigns/{id}/perturbation-cams', r);
    assert.equal(r.json.pointer, pointer, r.text);
    const cam = await call('POST', '/v1/cams', {body: {...CASE, cam: {bearing_od_mm: 10}, ...body}});
    assert.equal(cam.status, 422, 'POST /v1/cams refuses the same: ' + cam.text);
    assert.equal(cam.json.pointer, pointer);
  }
  assert.deepEqual([await stored(), await camsListed()], before, 'a refused label stores no cam');
  const longest = await call('POST', `/v1/campaigns/${c.id}/confirmation-cams`,
                             {body: {harmonic: 3, phase_deg: 10, amplitudes_deg: [1, 2], label: '𝜃'.repeat(120), notes: 'n'.repeat(4000)}});
  assert.equal(longest.status, 201, longest.text);
  assertContract('POST', '/v1/campaigns/{id}/confirmation-cams', longest);
  for (const item of longest.json.items) {
    const cam = await camOf(item.cam.id);
    assert.equal(cam.label, '𝜃'.repeat(120));
    assert.equal(cam.notes.length, 4000);
  }
  const conf = await call('POST', `/v1/campaigns/${c.id}/confirmation-cams`, {body: {harmonic: 3, phase_deg: 9.12, amplitudes_deg: [2.2]}});
  assert.equal(conf.status, 201, conf.text);
  assert.equal(conf.json.items[0].cam.label, `confirmation 3/Rev 2.2 deg at 9.12 deg (campaign ${c.id})`);

  // The single step: a label only with order_cam; the cam carries it.
  await addRun(c.id, {kind: 'baseline', hhc: [], vibration: await modelZ([])});
  for (const hhc of [[{harmonic: 3, sine_deg: 2}], [{harmonic: 3, cosine_deg: 2}]]) await addRun(c.id, {kind: 'perturbation', hhc, vibration: await modelZ(hhc)});
  const idn = `/v1/campaigns/${c.id}/identification`;
  const noOrder = await call('POST', idn, {body: {label: 'step 1'}});
  assert.equal(noOrder.status, 422, noOrder.text);
  assertContract('POST', '/v1/campaigns/{id}/identification', noOrder);
  assert.equal(noOrder.json.pointer, '/label');
  assert.equal(noOrder.json.code, 'conflicting_fields');
  const badStep = await call('POST', idn, {body: {order_cam: true, notes: 'n'.repeat(4001)}});
  assert.equal(badStep.status, 422, badStep.text);
  assert.equal(badStep.json.pointer, '/notes');
  const step = await call('POST', idn, {body: {order_cam: true, cam: {bearing_od_mm: 10}, label: 'step 1, rig A', notes: 'from two perturbation runs'}});
  assert.equal(step.status, 200, step.text);
  assertContract('POST', '/v1/campaigns/{id}/identification', step);
  assert.equal(step.json.cam.label, 'step 1, rig A');
  assert.equal((await camOf(step.json.cam.id)).notes, 'from two perturbation runs');
  const plain = await call('POST', idn, {body: {order_cam: true}});
  assert.equal(plain.status, 200, plain.text);
  const [s] = plain.json.identification.single_step.inputs;
  assert.match(plain.json.cam.label, new RegExp(`^single step 3/Rev ${Number(s.amplitude_deg.toPrecision(3))} deg at ${Number(s.phase_deg.toPrecision(3))} deg \\(campaign ${c.id}\\)$`));
  // Listed with the campaign as before: kinds in order.
  const listed = await call('GET', '/v1/campaigns/' + c.id);
  assert.deepEqual(listed.json.cams.map((k) => k.kind), ['perturbation', 'perturbation', 'perturbation', 'perturbation', 'confirmation',
                                                         'confirmation', 'confirmation', 'single_step', 'single_step']);
});

test('a campaign driven by the Kalman controller: each run updates the estimate; the next input with its confidence', async () => {
  const c = await newCampaign('kalman loop');
  const put = (body) => call('PUT', `/v1/campaigns/${c.id}/controller`, {body});
  // Bad settings are field errors, and store nothing.
  for (const [body, pointer, code] of [
    [{identification: 'rls', forgetting_factor: 1.5}, '/forgetting_factor', 'out_of_range'],
    [{identification: 'kalman', measurement_sd: -1}, '/measurement_sd', 'out_of_range'],
    [{identification: 'pid'}, '/identification', 'invalid_value'],
    [{identification: 'kalman', harmonics: [5]}, '/harmonics', 'conflicting_fields'],
  ]) {
    const r = await put(body);
    assert.equal(r.status, 422, r.text);
    assertContract('PUT', '/v1/campaigns/{id}/controller', r);
    assert.equal(r.json.pointer, pointer);
    assert.equal(r.json.code, code);
  }
  assert.equal((await call('GET', `/v1/campaigns/${c.id}`)).json.controller, null);
  const settings = {identification: 'kalman', measurement_sd: 1e-4};
  const p = await put(settings);
  assert.equal(p.status, 200, p.text);
  assertContract('PUT', '/v1/campaigns/{id}/controller', p);
  assert.deepEqual(p.json.controller, settings);
  assert.deepEqual((await call('GET', `/v1/campaigns/${c.id}`)).json.controller, settings);

  const identify = (body = {}) => call('POST', `/v1/campaigns/${c.id}/identification`, {body});
  const none = await identify();
  assert.equal(none.status, 422, none.text);
  assert.equal(none.json.pointer, '/runs');

  // Model-made runs: the plant is the model, so the first input is the model's own single step (the
  // optimisation operation's, on the exact matrix) and its run gets V down by 90 %.
  await addRun(c.id, {kind: 'baseline', hhc: [], vibration: await modelZ([])});
  const first = await identify({order_cam: true, cam: {bearing_od_mm: 10}});
  assert.equal(first.status, 200, first.text);
  assertContract('POST', '/v1/campaigns/{id}/identification', first);
  const k1 = first.json.controller;
  assert.equal(k1.identification, 'kalman');
  assert.equal(k1.runs_used, 1);
  assert.equal(k1.status, 'running');
  assert.equal(k1.next.status, 'ok');
  assert.ok(k1.next.predicted_j_sd > 0, 'the start matrix is uncertain');
  const opt = await call('POST', '/v1/optimisations',
                         {body: {...CASE, optimisation: {method: 'single_step', harmonics: [3], sensitivity_scheme: 'exact'}}});
  assert.equal(opt.status, 200, opt.text);
  const u = k1.next.inputs[0], uo = opt.json.inputs[0];
  assert.ok(Math.abs(u.sine_deg - uo.sine_deg) < 1e-6 && Math.abs(u.cosine_deg - uo.cosine_deg) < 1e-6,
            JSON.stringify([u, uo]));
  assert.ok(first.json.cam.links.stl, 'the next cam is ordered');
  const listed = (await call('GET', `/v1/campaigns/${c.id}`)).json.cams;
  assert.equal(listed.at(-1).kind, 'single_step');
  assert.equal(listed.at(-1).cam_id, first.json.cam.id);

  const hhc = k1.next.inputs.map(({harmonic, sine_deg, cosine_deg}) => ({harmonic, sine_deg, cosine_deg}));
  const measured = await modelZ(hhc);
  await addRun(c.id, {kind: 'optimum', hhc, cam_id: first.json.cam.id, vibration: measured});
  const second = await identify();
  assert.equal(second.status, 200, second.text);
  assertContract('POST', '/v1/campaigns/{id}/identification', second);
  const k2 = second.json.controller;
  assert.equal(k2.runs_used, 2);
  assert.equal(k2.control_runs, 1);
  assert.equal(k2.measured_j.length, 2);
  assert.ok(Math.abs(k2.measured_j[1] - measured.j) <= 1e-12 * measured.j + 1e-300);
  assert.ok(k2.measured_j[1] <= 0.01 * k2.measured_j[0], 'V down by 90 %');
  assert.equal(k2.status, 'target_reached');
  // The run near the proposed input makes the prediction there far more certain than the start matrix was.
  assert.ok(k2.next.predicted_j_sd < 0.1 * k1.next.predicted_j_sd, JSON.stringify([k1.next, k2.next]));
  assert.ok(k2.estimate.identified);
  assert.equal(k2.estimate.matrix.length, 16);

  // Back to the batch identification (the default): it needs perturbation runs.
  const d = await call('DELETE', `/v1/campaigns/${c.id}/controller`);
  assert.equal(d.status, 204);
  assertContract('DELETE', '/v1/campaigns/{id}/controller', d);
  const batch = await identify();
  assert.equal(batch.status, 422, batch.text);
  assert.equal((await call('GET', `/v1/campaigns/${c.id}`)).json.controller, null);
});

test('bad campaign requests: 404, 400, 422 with pointers, and nothing stored after a failed run', async () => {
  const ghost = '01M9S5EW45V5B7M7RQ88JDR50T';
  for (const [m, u, tpl, body] of [['GET', `/v1/campaigns/${ghost}`, '/v1/campaigns/{id}'],
                                   ['POST', `/v1/campaigns/${ghost}/runs`, '/v1/campaigns/{id}/runs', {kind: 'other', vibration: {z: []}}],
                                   ['POST', `/v1/campaigns/${ghost}/identification`, '/v1/campaigns/{id}/identification', {}],
                                   ['POST', `/v1/campaigns/${ghost}/perturbation-cams`, '/v1/campaigns/{id}/perturbation-cams', {harmonic: 3, amplitudes_deg: [3]}]]) {
    const r = await call(m, u, {body});
    assert.equal(r.status, 404, u);
    assertContract(m, tpl, r);
    assert.equal(r.json.code, 'not_found');
  }
  const c0 = await newCampaign('no runs');
  const noRun = await call('GET', `/v1/campaigns/${c0.id}/runs/${ghost}`);
  assert.equal(noRun.status, 404);
  assertContract('GET', '/v1/campaigns/{id}/runs/{run_id}', noRun);
  const badRun = await call('GET', `/v1/campaigns/${c0.id}/runs/x`);
  assert.equal(badRun.status, 400);
  assertContract('GET', '/v1/campaigns/{id}/runs/{run_id}', badRun);
  const bad = await call('GET', '/v1/campaigns/not-an-id');
  assert.equal(bad.status, 400);
  assertContract('GET', '/v1/campaigns/{id}', bad);

  const expect422 = (r, method, tpl, pointer) => {
    assert.equal(r.status, 422, r.text);
    assertContract(method, tpl, r);
    assert.equal(r.json.pointer, pointer, r.text);
  };
  expect422(await call('POST', '/v1/campaigns', {body: {name: 'x', case: {operating_point: {rpm: -1}}}}), 'POST', '/v1/campaigns', '/case/operating_point/rpm');
  expect422(await call('POST', '/v1/campaigns', {body: {case: CASE}}), 'POST', '/v1/campaigns', '/name');
  expect422(await call('POST', '/v1/campaigns', {body: {name: 'x', case: {...CASE, hhc: []}}}), 'POST', '/v1/campaigns', '/case/hhc');

  const c = await newCampaign('bad runs');
  const runs = `/v1/campaigns/${c.id}/runs`, ident = `/v1/campaigns/${c.id}/identification`;
  const z0 = (await modelZ([])).z;
  // No baseline yet.
  expect422(await call('POST', ident, {body: {}}), 'POST', '/v1/campaigns/{id}/identification', '/runs');

  // Malformed runs: each 422 with its pointer, none stored.
  const unsorted = await recordFor(z0);
  [unsorted.time[5], unsorted.time[6]] = [unsorted.time[6], unsorted.time[5]];
  expect422(await call('POST', runs, {body: {kind: 'baseline', hhc: [], reduction: {record: unsorted}}}), 'POST', '/v1/campaigns/{id}/runs', '/reduction/record/time/6');
  const nan = await recordFor(z0);
  nan.fx[10] = 'NaN';
  expect422(await call('POST', runs, {body: {kind: 'baseline', reduction: {record: nan}}}), 'POST', '/v1/campaigns/{id}/runs', '/reduction/record/fx/10');
  const units = await recordFor(z0);
  units.units.force = 'newton';
  expect422(await call('POST', runs, {body: {kind: 'baseline', reduction: {record: units}}}), 'POST', '/v1/campaigns/{id}/runs', '/reduction/record/units/force');
  expect422(await call('POST', runs, {body: {kind: 'baseline', vibration: {z: [1, 2]}}}), 'POST', '/v1/campaigns/{id}/runs', '/vibration/z');
  expect422(await call('POST', runs, {body: {kind: 'guess', vibration: {z: z0}}}), 'POST', '/v1/campaigns/{id}/runs', '/kind');
  expect422(await call('POST', runs, {body: {kind: 'perturbation', hhc: [{harmonic: 3, sine_deg: 90}], vibration: {z: z0}}}), 'POST', '/v1/campaigns/{id}/runs', '/hhc/0/sine_deg');
  expect422(await call('POST', runs, {body: {kind: 'baseline', vibration: {z: z0}, reduction: {record: units}}}), 'POST', '/v1/campaigns/{id}/runs', '/reduction');
  expect422(await call('POST', runs, {body: {kind: 'baseline', cam_id: c.id, vibration: {z: z0}}}), 'POST', '/v1/campaigns/{id}/runs', '/cam_id');
  let g = await call('GET', '/v1/campaigns/' + c.id);
  assert.equal(g.json.run_count, 0, 'nothing stored after failed runs');
  assert.deepEqual(g.json.runs, []);

  // Two baselines: identification names the second.
  await addRun(c.id, {kind: 'baseline', hhc: [], vibration: {z: z0}});
  expect422(await call('POST', ident, {body: {}}), 'POST', '/v1/campaigns/{id}/identification', '/runs');  // no perturbations
  await addRun(c.id, {kind: 'baseline', hhc: [], vibration: {z: z0}});
  const two = await call('POST', ident, {body: {}});
  expect422(two, 'POST', '/v1/campaigns/{id}/identification', '/runs/1');
  assert.match(two.json.detail, /2 baseline runs/);
  expect422(await call('POST', ident, {body: {cam: {}}}), 'POST', '/v1/campaigns/{id}/identification', '/cam');
  // The second baseline was a mistake: removed, identification is back to wanting perturbations.
  const second = (await call('GET', '/v1/campaigns/' + c.id)).json.runs[1].id;
  const del = await call('DELETE', `${runs}/${second}`);
  assert.equal(del.status, 204, del.text);
  assert.equal(del.text, '');
  const again = await call('DELETE', `${runs}/${second}`);
  assert.equal(again.status, 404);
  assertContract('DELETE', '/v1/campaigns/{id}/runs/{run_id}', again);
  const badDel = await call('DELETE', `${runs}/not-a-run`);
  assert.equal(badDel.status, 400);
  assertContract('DELETE', '/v1/campaigns/{id}/runs/{run_id}', badDel);
  const one = await call('POST', ident, {body: {}});
  expect422(one, 'POST', '/v1/campaigns/{id}/identification', '/runs');
  assert.doesNotMatch(one.json.detail, /baseline runs/);
  await addRun(c.id, {kind: 'baseline', hhc: [], vibration: {z: z0}});  // as the checks below expect

  // Errors about a run point at it in the campaign document.
  const c2 = await newCampaign('pointer mapping');
  await addRun(c2.id, {kind: 'baseline', hhc: [], vibration: {z: z0}});
  await addRun(c2.id, {kind: 'other', hhc: [], vibration: {z: z0}});
  await addRun(c2.id, {kind: 'perturbation', hhc: [{harmonic: 4, sine_deg: 2}], vibration: {z: z0}});
  expect422(await call('POST', `/v1/campaigns/${c2.id}/identification`, {body: {}}), 'POST', '/v1/campaigns/{id}/identification', '/runs/2/hhc/0/harmonic');

  // Perturbation cams: a harmonic the campaign does not identify, an amplitude out of range.
  const pc = `/v1/campaigns/${c.id}/perturbation-cams`;
  expect422(await call('POST', pc, {body: {harmonic: 4, amplitudes_deg: [3]}}), 'POST', '/v1/campaigns/{id}/perturbation-cams', '/harmonic');
  expect422(await call('POST', pc, {body: {harmonic: 3, amplitudes_deg: [3, 0]}}), 'POST', '/v1/campaigns/{id}/perturbation-cams', '/amplitudes_deg/1');
  // The last of the set fails its pressure-angle check (cosine, 20 deg): none of the set is stored.
  const stored = async () => Number((await call('GET', '/metrics')).text.match(/^cyclo_cams_stored (\d+)$/m)[1]);
  const before = await stored();
  const failing = await call('POST', pc, {body: {harmonic: 3, amplitudes_deg: [3, 20], cam: {bearing_od_mm: 10, pressure_angle_limit_deg: 60}}});
  expect422(failing, 'POST', '/v1/campaigns/{id}/perturbation-cams', '/cam');
  assert.equal(failing.json.code, 'infeasible');
  assert.equal(await stored(), before, 'a failed set stores no cam');
  g = await call('GET', '/v1/campaigns/' + c.id);
  assertContract('GET', '/v1/campaigns/{id}', g);
  assert.equal(g.json.run_count, 2);
});

// Record plausibility (issue 11; README "Record plausibility"): the speed against the campaign's rpm (5 %),
// the sample rate (4 samples per 16/Rev period) refuse, each storing nothing (the store is read back after
// every refusal); a thrust outside 1/3..3 times the model's is stored with a warning.
test('implausible records: wrong time unit and too slow sampling are refused and store nothing; a force far from the model warns', async () => {
  const c = await newCampaign('plausibility');
  const runs = `/v1/campaigns/${c.id}/runs`;
  const stored = async () => {
    const g = await call('GET', '/v1/campaigns/' + c.id);
    assert.equal(g.status, 200, g.text);
    assertContract('GET', '/v1/campaigns/{id}', g);
    return g.json;
  };

  // Times in seconds labelled "ms": the record reads at 600 000 rpm in a 600 rpm campaign.
  const ms = record([]);
  ms.units.time = 'ms';
  let r = await call('POST', runs, {body: {kind: 'baseline', hhc: [], reduction: {record: ms}}});
  assert.equal(r.status, 422, r.text);
  assertContract('POST', '/v1/campaigns/{id}/runs', r);
  assert.equal(r.json.code, 'invalid_value');
  assert.equal(r.json.pointer, '/reduction/record/units/time');
  assert.match(r.json.errors[0].expected, /within 5 % of the campaign's 600 rpm/);
  assert.match(r.json.errors[0].got, /^600000 rpm/);
  assert.match(r.json.detail, /likely cause: the record's time unit/);
  let g = await stored();
  assert.equal(g.run_count, 0, 'nothing stored after the wrong time unit');
  assert.deepEqual(g.runs, []);

  // A record from a 660 rpm run (10 % fast) in the 600 rpm campaign: refused too.
  const fast = record([]);
  fast.time = fast.time.map((t) => t / 1.1);
  r = await call('POST', runs, {body: {kind: 'baseline', hhc: [], reduction: {record: fast}}});
  assert.equal(r.status, 422, r.text);
  assert.equal(r.json.pointer, '/reduction/record/units/time');
  assert.match(r.json.errors[0].got, /^660 rpm/);
  g = await stored();
  assert.equal(g.run_count, 0, 'nothing stored after the wrong speed');

  // Every fifth sample: 400 Hz at 10 rev/s, 2.5 samples per 16/Rev period (160 Hz), fewer than 4.
  const slow = record([]);
  for (const k of ['time', 'fx', 'fy', 'mz', 'pulse']) slow[k] = slow[k].filter((_, i) => i % 5 === 0);
  r = await call('POST', runs, {body: {kind: 'baseline', hhc: [], reduction: {record: slow}}});
  assert.equal(r.status, 422, r.text);
  assertContract('POST', '/v1/campaigns/{id}/runs', r);
  assert.equal(r.json.code, 'out_of_range');
  assert.equal(r.json.pointer, '/reduction/record/time');
  assert.match(r.json.errors[0].expected, /at least 4 samples per 16\/Rev period: a sample rate of at least 640 Hz at 600 rpm/);
  assert.match(r.json.errors[0].got, /^40[01](\.\d+)? Hz \(2\.5\d* samples per period\)/);
  g = await stored();
  assert.equal(g.run_count, 0, 'nothing stored after the slow record');
  // The same refusal from POST /v1/reductions, which checks every record.
  r = await call('POST', '/v1/reductions', {body: {record: slow}});
  assert.equal(r.status, 422, r.text);
  assert.equal(r.json.pointer, '/record/time');

  // Newtons labelled kN: the thrust reads 1000 times the model's. Stored, with a warning.
  const kn = record([]);
  kn.units.force = 'kN';
  r = await call('POST', runs, {body: {kind: 'baseline', hhc: [], reduction: {record: kn}}});
  assert.equal(r.status, 201, r.text);
  assertContract('POST', '/v1/campaigns/{id}/runs', r);
  assert.equal(r.json.warnings.length, 1);
  assert.equal(r.json.warnings[0].code, 'implausible_force');
  assert.equal(r.json.warnings[0].pointer, '/reduction/record/units/force');
  assert.ok(Math.abs(r.json.warnings[0].measured_thrust_n / r.json.warnings[0].model_thrust_n / 1000 - 1) < 0.05);
  // A record in its true unit: no warning.
  r = await call('POST', runs, {body: {kind: 'other', hhc: [], reduction: {record: record([])}}});
  assert.equal(r.status, 201, r.text);
  assert.deepEqual(r.json.warnings, []);
  g = await stored();
  assert.equal(g.run_count, 2);
});

test('campaigns persist across a restart; writes need the write scope when tokens are configured', async () => {
  const WRITE = 'w-0123456789abcdef0123', READ = 'r-0123456789abcdef0123';
  const f = path.join(tempDir(), 'tokens');
  fs.writeFileSync(f, `${WRITE} write\n${READ} read\n`);
  const dataDir = tempDir();
  let s = await startService({dataDir, args: ['--tokens-file', f]});
  let id, orderedCams;
  try {
    const body = {name: 'auth', case: CASE};
    const none = await request(s.base, 'POST', '/v1/campaigns', {body});
    assert.equal(none.status, 401);
    assertContract('POST', '/v1/campaigns', none);
    const ro = await request(s.base, 'POST', '/v1/campaigns', {body, token: READ});
    assert.equal(ro.status, 403);
    assertContract('POST', '/v1/campaigns', ro);
    const ok = await request(s.base, 'POST', '/v1/campaigns', {body, token: WRITE});
    assert.equal(ok.status, 201, ok.text);
    id = ok.json.id;
    const z = (await request(s.base, 'POST', '/v1/performance', {body: CASE, token: WRITE})).json.vibration.z;
    const runRo = await request(s.base, 'POST', `/v1/campaigns/${id}/runs`, {body: {kind: 'baseline', vibration: {z}}, token: READ});
    assert.equal(runRo.status, 403);
    assertContract('POST', '/v1/campaigns/{id}/runs', runRo);
    assert.equal((await request(s.base, 'POST', `/v1/campaigns/${id}/runs`, {body: {kind: 'baseline', vibration: {z}}, token: WRITE})).status, 201);
    const pc = await request(s.base, 'POST', `/v1/campaigns/${id}/perturbation-cams`, {body: {harmonic: 3, amplitudes_deg: [2]}, token: WRITE});
    assert.equal(pc.status, 201, pc.text);
    orderedCams = pc.json.items.map((i) => i.cam.id);
    const read = await request(s.base, 'GET', '/v1/campaigns/' + id, {token: READ});
    assert.equal(read.status, 200);
    const table = {points: [{frequency_hz: 0, magnitude: 1, phase_deg: 0}, {frequency_hz: 200, magnitude: 1.2, phase_deg: -20}]};
    const calRo = await request(s.base, 'POST', '/v1/calibrations', {body: {name: 'kept', fx: table}, token: READ});
    assert.equal(calRo.status, 403);
    assertContract('POST', '/v1/calibrations', calRo);
    assert.equal((await request(s.base, 'POST', '/v1/calibrations', {body: {name: 'kept', fx: table}, token: WRITE})).status, 201);
  } finally { await s.stop(); }
  s = await startService({dataDir});
  try {
    const g = await request(s.base, 'GET', '/v1/campaigns/' + id);
    assert.equal(g.status, 200);
    assertContract('GET', '/v1/campaigns/{id}', g);
    assert.equal(g.json.runs.length, 1);
    assert.equal(g.json.runs[0].kind, 'baseline');
    // The campaign's cams after the restart: which cam is which (issue 11 item 5).
    assert.deepEqual(g.json.cams.map((k) => [k.kind, k.component, k.amplitude_deg, k.cam_id]),
                     [['perturbation', 'sine', 2, orderedCams[0]], ['perturbation', 'cosine', 2, orderedCams[1]]]);
    const cal = await request(s.base, 'GET', '/v1/calibrations/kept');
    assert.equal(cal.status, 200);
    assert.equal(cal.json.axes.fx.points[1].magnitude, 1.2);
  } finally { await s.stop(); }
});

// The rig's transfer functions stored by name (thesis 4.5): computed from shaker records, named by
// reductions and as a campaign's default, never changed once stored.
test('stored calibrations: shaker records in, tables out, used by name in reductions and campaigns', async () => {
  const mag = (f) => 1 + 0.5 * (f / 200) ** 2, phaseDeg = (f) => -30 * f / 200;
  const round = (x) => Number(x.toPrecision(9));
  const shaker = [5, 10, 20, 40, 60, 80, 100, 120, 140, 160, 180, 200].map((f) => {
    const time = [], input = [], output = [];
    for (let i = 0; i < 800; ++i) {  // 2 kHz, 0.4 s: whole periods at every test frequency
      const t = i / 2000, w = 2 * Math.PI * f;
      time.push(t);
      input.push(round(Math.sin(w * t)));
      output.push(round(mag(f) * Math.sin(w * t + phaseDeg(f) * Math.PI / 180)));
    }
    return {frequency_hz: f, units: {time: 's', force: 'N'}, time, input, output};
  });
  const name = 'rig-a.2026-12-14';
  const list = async () => (await call('GET', '/v1/calibrations?limit=100')).json.items.map((c) => c.name);

  // A malformed shaker record stores nothing.
  const broken = structuredClone(shaker);
  broken[0].output[3] = 'NaN';
  const bad = await call('POST', '/v1/calibrations', {body: {name, fx: {shaker: broken}}});
  assert.equal(bad.status, 422, bad.text);
  assertContract('POST', '/v1/calibrations', bad);
  assert.equal(bad.json.pointer, '/fx/shaker/0/output/3');
  for (const [body, pointer] of [[{fx: {shaker}}, '/name'], [{name: 'a b', fx: {shaker}}, '/name'], [{name}, '/fx']]) {
    const r = await call('POST', '/v1/calibrations', {body});
    assert.equal(r.status, 422, r.text);
    assert.equal(r.json.pointer, pointer);
  }
  assert.ok(!(await list()).includes(name), 'nothing stored after failed requests');

  const r = await call('POST', '/v1/calibrations', {body: {name, description: 'shaker test', fx: {shaker}, fy: {shaker}}});
  assert.equal(r.status, 201, r.text);
  assertContract('POST', '/v1/calibrations', r);
  assert.equal(r.headers.get('location'), '/v1/calibrations/' + name);
  const fx = r.json.axes.fx;
  assert.equal(fx.source, 'shaker');
  assert.equal(fx.points.length, 12);
  assert.deepEqual(fx.near_resonance_hz, [], 'a smooth rig response has no resonance');
  for (const p of fx.points) {
    assert.ok(Math.abs(p.magnitude / mag(p.frequency_hz) - 1) < 1e-6, `|H(${p.frequency_hz})| = ${p.magnitude}`);
    assert.ok(Math.abs(p.phase_deg - phaseDeg(p.frequency_hz)) < 1e-4, `phase at ${p.frequency_hz}: ${p.phase_deg}`);
  }
  const again = await call('POST', '/v1/calibrations', {body: {name, fx: {points: fx.points}}});
  assert.equal(again.status, 409, again.text);
  assertContract('POST', '/v1/calibrations', again);
  assert.equal(again.json.code, 'name_taken');
  const g = await call('GET', '/v1/calibrations/' + name);
  assert.equal(g.status, 200);
  assertContract('GET', '/v1/calibrations/{name}', g);
  assert.deepEqual(g.json.axes, r.json.axes, 'stored unchanged by the refused second post');
  const page = await call('GET', '/v1/calibrations');
  assertContract('GET', '/v1/calibrations', page);
  assert.ok(page.json.items.some((c) => c.name === name));
  const none = await call('GET', '/v1/calibrations/rig-z');
  assert.equal(none.status, 404);
  assertContract('GET', '/v1/calibrations/{name}', none);
  const badName = await call('GET', '/v1/calibrations/bad!name');
  assert.equal(badName.status, 400);
  assertContract('GET', '/v1/calibrations/{name}', badName);

  // A reduction names it: the correction is the inline one's, and |G_4| = |F_4| / |H(40 Hz)|.
  const rec = record([{axis: 'fx', n: 4, sine: 0, cosine: 0.05}, {axis: 'fy', n: 4, sine: -0.06, cosine: 0}]);
  const named = await call('POST', '/v1/reductions', {body: {record: rec, calibration: name}});
  assert.equal(named.status, 200, named.text);
  assertContract('POST', '/v1/reductions', named);
  const inline = await call('POST', '/v1/reductions', {body: {record: rec, calibration: {fx: {shaker}, fy: {shaker}}}});
  // The same correction, but for the round-off of the stored table's degrees (rad -> deg -> rad).
  for (const axis of ['fx', 'fy']) {
    named.json.corrected[axis].forEach((h, i) => {
      const o = inline.json.corrected[axis][i];
      for (const k of ['sine', 'cosine', 'amplitude', 'h_magnitude', 'h_phase_deg'])
        assert.ok(Math.abs(h[k] - o[k]) <= 1e-12 * (1 + Math.abs(o[k])), `${axis} n=${h.n} ${k}: ${h[k]} vs ${o[k]}`);
    });
  }
  assert.deepEqual(named.json.calibration, {name, axes: ['fx', 'fy']});
  assert.equal(inline.json.calibration.name, null);
  const g4 = named.json.corrected.fx[3];
  assert.ok(Math.abs(g4.amplitude - 0.05 / mag(40)) < g4.amplitude_ci95 + 1e-4, JSON.stringify(g4));
  const unknown = await call('POST', '/v1/reductions', {body: {record: rec, calibration: 'rig-z'}});
  assert.equal(unknown.status, 422);
  assert.equal(unknown.json.pointer, '/calibration');

  // A campaign's default calibration corrects its runs' records.
  const noCal = await call('POST', '/v1/campaigns', {body: {name: 'x', case: CASE, calibration: 'rig-z'}});
  assert.equal(noCal.status, 422);
  assert.equal(noCal.json.pointer, '/calibration');
  const c = await call('POST', '/v1/campaigns', {body: {name: 'calibrated rig', case: CASE, calibration: name}});
  assert.equal(c.status, 201, c.text);
  assertContract('POST', '/v1/campaigns', c);
  assert.equal(c.json.calibration, name);
  const run = await addRun(c.json.id, {kind: 'baseline', reduction: {record: rec}});
  assert.equal(run.json.measured.source, 'corrected');
  assert.deepEqual(run.json.measured.z, named.json.vibration.z, 'the campaign\'s calibration, as the named reduction');
  const detail = await call('GET', `/v1/campaigns/${c.json.id}/runs/${run.json.id}`);
  assertContract('GET', '/v1/campaigns/{id}/runs/{run_id}', detail);
  assert.equal(detail.json.reduction.calibration.name, name);
});

// The identified m x_g is part of the campaign's state: stored by the identification with the runs it used, shown
// by GET /v1/campaigns/{id} as the least-squares fit of those runs' stored data gives it (the oracle below: the
// runs' measured z and the model z stored with them, and the inertial z per unit m x_g from two performance
// evaluations), marked stale once a run is added and current again when the runs are those it used.
test('a campaign keeps the mass moment its identification fitted and marks it stale when its runs change', async () => {
  const MXG = 0.05 * 0.006;  // the rig's blade: 50 g, centre of gravity 6 mm behind the pitch axis
  const plant = {...CASE, rotor: {blade_mass_kg: 0.05, cg_behind_pitch_axis_m: 0.006, pitch_inertia_kg_m2: 1e-5},
                 model: {hub_loads: 'total'}};
  const c = await newCampaign('stored m x_g');
  const fresh = await call('GET', `/v1/campaigns/${c.id}`);
  assert.equal(fresh.json.mass_moment, null, 'never identified');
  const inputs = [[], [{harmonic: 3, sine_deg: 3}], [{harmonic: 3, cosine_deg: 3}], [{harmonic: 3, sine_deg: 1}]];
  const kinds = ['baseline', 'perturbation', 'perturbation', 'other'];
  const unit = [];
  for (const [k, hhc] of inputs.entries()) {
    const total = await call('POST', '/v1/performance', {body: {...plant, hhc}});
    assert.equal(total.status, 200, total.text);
    const aero = await modelZ(hhc);
    unit.push(total.json.vibration.z.map((z, i) => (z - aero.z[i]) / MXG));
    // The measurement: the rig's total hub load and a fixed scatter pattern standing for noise.
    const z = total.json.vibration.z.map((v, i) => v + 2e-5 * (((3 * i + 5 * k) % 7) - 3));
    await addRun(c.id, {kind: kinds[k], hhc, vibration: {z}});
  }
  const ident = await call('POST', `/v1/campaigns/${c.id}/identification`, {body: {}});
  assert.equal(ident.status, 200, ident.text);
  const shown = await call('GET', `/v1/campaigns/${c.id}`);
  assertContract('GET', '/v1/campaigns/{id}', shown);
  const mm = shown.json.mass_moment;
  assert.equal(mm.status, 'identified');
  assert.deepEqual(mm.runs, shown.json.runs.map((r) => r.id));
  // The oracle: m x_g = sum g.(z - a) / sum g.g over every entry of every run, sd = rms residual / |g|.
  let gg = 0, gy = 0, n = 0;
  shown.json.runs.forEach((r, k) => r.measured.z.forEach((z, i) => {
    gg += unit[k][i] ** 2;
    gy += unit[k][i] * (z - r.model.z[i]);
    ++n;
  }));
  const estimate = gy / gg;
  let ss = 0;
  shown.json.runs.forEach((r, k) => r.measured.z.forEach((z, i) => { ss += (z - r.model.z[i] - estimate * unit[k][i]) ** 2; }));
  const sd = Math.sqrt(ss / (n - 1)) / Math.sqrt(gg);
  // Tolerances: the fit's inertial response per unit m x_g is the model's own (rotor/inertial_loads.h), the
  // oracle's a difference of two evaluations of 1e-3-scale z, good to ~1e-9 of it.
  const kEstimateRelTol = 1e-6, kSdRelTol = 1e-4;
  assert.ok(Math.abs(mm.estimate_kg_m - estimate) <= kEstimateRelTol * Math.abs(estimate), `${mm.estimate_kg_m} vs ${estimate}`);
  assert.ok(Math.abs(mm.sd_kg_m - sd) <= kSdRelTol * sd, `${mm.sd_kg_m} vs ${sd}`);
  assert.ok(Math.abs(estimate - MXG) < 4 * sd + 1e-3 * MXG, `the rig's ${MXG} within the scatter of ${estimate} +- ${sd}`);
  assert.equal(mm.estimate_kg_m, ident.json.mass_moment.estimate_kg_m, 'the identification\'s own answer, stored');
  assert.equal(mm.entries, n);

  // A run added since: marked stale, the record kept beside it; deleted again: the runs it used, current.
  const extra = await addRun(c.id, {kind: 'other', hhc: inputs[3], vibration: {z: shown.json.runs[3].measured.z}});
  const stale = await call('GET', `/v1/campaigns/${c.id}`);
  assertContract('GET', '/v1/campaigns/{id}', stale);
  assert.equal(stale.json.mass_moment.status, 'stale');
  assert.equal(stale.json.mass_moment.estimate_kg_m, undefined, 'a stale value is never shown as current');
  assert.match(stale.json.mass_moment.reason, /1 added, 0 deleted/);
  assert.deepEqual(stale.json.mass_moment.identified, mm);
  assert.equal((await call('DELETE', `/v1/campaigns/${c.id}/runs/${extra.json.id}`)).status, 204);
  assert.deepEqual((await call('GET', `/v1/campaigns/${c.id}`)).json.mass_moment, mm);
  const gone = await call('DELETE', `/v1/campaigns/${c.id}/runs/${shown.json.runs[3].id}`);
  assert.equal(gone.status, 204);
  assert.match((await call('GET', `/v1/campaigns/${c.id}`)).json.mass_moment.reason, /0 added, 1 deleted/);
  // Identified again: the three runs left (the baseline and both perturbations).
  assert.equal((await call('POST', `/v1/campaigns/${c.id}/identification`, {body: {}})).status, 200);
  const again = (await call('GET', `/v1/campaigns/${c.id}`)).json.mass_moment;
  assert.equal(again.status, 'identified');
  assert.equal(again.runs.length, 3);
  assert.equal(again.entries, 3 * unit[0].length);
});

// One codec: `cyclo campaign` on a file of the same runs answers what the stored campaign answers.
test('the CLI campaign and the stored campaign identify the same matrix and single step', async () => {
  const c = await newCampaign('cli twin');
  const runs = [];
  for (const [kind, hhc] of [['baseline', []], ['perturbation', [{harmonic: 3, sine_deg: 3}]], ['perturbation', [{harmonic: 3, cosine_deg: 3}]],
                             ['other', [{harmonic: 3, sine_deg: 1}]]]) {
    const run = {kind, hhc, vibration: {z: (await modelZ(hhc)).z}};
    runs.push(run);
    await addRun(c.id, run);
  }
  const svc2 = await call('POST', `/v1/campaigns/${c.id}/identification`, {body: {}});
  assert.equal(svc2.status, 200, svc2.text);
  const out = execFileSync(path.join(BIN, 'cyclo'), ['campaign', '-', '--compact', '--quiet'],
                           {input: JSON.stringify({case: CASE, harmonics: [3], runs})});
  const cli = JSON.parse(out);
  assert.deepEqual(cli.identification, svc2.json.identification);
  assert.equal(cli.baseline_run, 'runs/0');
  assert.deepEqual(cli.perturbation_runs, ['runs/1', 'runs/2']);
  // The blade's mass moment from the same runs: they are the aerodynamic model's, so m x_g is zero to round-off
  // (beside the case's 2.2e-4 kg m); with "identified" the comparisons use that blade.
  assert.equal(svc2.json.mass_moment.status, 'identified');
  assert.equal(svc2.json.mass_moment.model, 'case');
  assert.equal(cli.mass_moment.estimate_kg_m, svc2.json.mass_moment.estimate_kg_m);
  // What the stored campaign keeps of it, and what the CLI prints as the campaign's (its runs by position).
  const kept = (await call('GET', `/v1/campaigns/${c.id}`)).json.mass_moment;
  assert.equal(kept.estimate_kg_m, svc2.json.mass_moment.estimate_kg_m);
  assert.equal(cli.campaign.mass_moment.estimate_kg_m, kept.estimate_kg_m);
  assert.deepEqual(cli.campaign.mass_moment.runs, ['runs/0', 'runs/1', 'runs/2', 'runs/3']);
  assert.ok(Math.abs(svc2.json.mass_moment.estimate_kg_m) < 1e-9 * svc2.json.mass_moment.case_kg_m, svc2.json.mass_moment.estimate_kg_m);
  const svc3 = await call('POST', `/v1/campaigns/${c.id}/identification`, {body: {mass_moment: 'identified'}});
  assert.equal(svc3.status, 200, svc3.text);
  assertContract('POST', '/v1/campaigns/{id}/identification', svc3);
  assert.equal(svc3.json.mass_moment.model, 'identified');
  assert.equal(svc3.json.mass_moment.model_case.hub_loads, 'total');
  // m x_g = 0: the total hub load is the aerodynamic one, so the model's matrix is the case's.
  assert.ok(Math.abs(svc3.json.identification.model.relative_difference - svc2.json.identification.model.relative_difference) < 1e-9);

  // Driven by a controller, both replay the same runs through it and propose the same next input.
  const controller = {identification: 'rls', start: 'perturbations', measurement_sd: 1e-4};
  assert.equal((await call('PUT', `/v1/campaigns/${c.id}/controller`, {body: controller})).status, 200);
  const loop = await call('POST', `/v1/campaigns/${c.id}/identification`, {body: {}});
  assert.equal(loop.status, 200, loop.text);
  const cliLoop = JSON.parse(execFileSync(path.join(BIN, 'cyclo'), ['campaign', '-', '--compact', '--quiet'],
                                          {input: JSON.stringify({case: CASE, harmonics: [3], runs, controller})}));
  assert.equal(cliLoop.controller.baseline_run, 'runs/0');
  const {baseline_run: _a, ...fromCli} = cliLoop.controller;
  const {baseline_run: _b, ...fromService} = loop.json.controller;
  assert.deepEqual(fromCli, fromService);
  assert.equal(fromService.runs_used, 4);
  assert.equal(fromService.control_runs, 1);
});

// A record of rig size goes through under the default body limit: 20 s at 5 kHz (200 revolutions), ~4 MB of CSV.
test('a rig-sized record (100 000 samples as CSV) is reduced under the default body limit', async () => {
  const rows = ['time,fx,fy,mz,pulse'];
  for (let i = 0; i < 100000; ++i) {
    const t = i / 5000, psi = 2 * Math.PI * 10 * t;
    rows.push(`${t.toFixed(5)},${(-0.1 - 0.05 * Math.cos(4 * psi)).toFixed(6)},${(0.56 - 0.06 * Math.sin(4 * psi)).toFixed(6)},0.047,${(psi % (2 * Math.PI)) < 0.1 ? 1 : 0}`);
  }
  const body = {record: {units: {time: 's', force: 'N', torque: 'N m'}, csv: rows.join('\n') + '\n'}};
  assert.ok(JSON.stringify(body).length > 3e6, 'a record of several megabytes');
  const r = await call('POST', '/v1/reductions', {body});
  assert.equal(r.status, 200, r.text.slice(0, 400));
  assertContract('POST', '/v1/reductions', r);
  assert.ok(r.json.revolutions >= 198, `revolutions ${r.json.revolutions}`);
  // The half-width shrinks as 1/sqrt(N) over revolutions: the 4/Rev cosine of Fx to within its own 95 % interval.
  const h4 = r.json.channels.fx.harmonics[3];
  assert.ok(Math.abs(h4.cosine + 0.05) < h4.cosine_ci95 + 5e-5, JSON.stringify(h4));
});
