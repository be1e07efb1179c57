// Every operation of api/openapi.yaml against the running service; every body validated with ajv.
import {test, before, after} from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {execFileSync} from 'node:child_process';
import {startService, request, assertContract, waitJob, smallCam, readZip, SOURCE, STORE, BIN, tempDir} from './lib/harness.mjs';

let svc;
before(async () => { svc = await startService(); });
after(async () => { await svc.stop(); });

const call = (m, u, o) => request(svc.base, m, u, o);

test('GET /healthz, /openapi.yaml, / and the page assets', async () => {
  const h = await call('GET', '/healthz');
  assert.equal(h.status, 200);
  assertContract('GET', '/healthz', h);
  assert.equal(h.json.schema_version, 11);
  assert.equal(h.json.store, STORE, 'the backend the suite runs on (CYCLO_TEST_STORE)');
  assert.match(h.headers.get('x-request-id'), /^[0-9A-Z]{26}$/);

  const o = await call('GET', '/openapi.yaml');
  assert.equal(o.status, 200);
  assertContract('GET', '/openapi.yaml', o);
  assert.equal(o.text, fs.readFileSync(path.join(SOURCE, 'api/openapi.yaml'), 'utf8'), 'the embedded contract is the source file');

  const page = await call('GET', '/');
  assert.equal(page.status, 200);
  assertContract('GET', '/', page);
  assert.match(page.text, /<form id="form"/);
  assert.doesNotMatch(page.text, /https?:\/\/(?!127\.0\.0\.1)/, 'no external resources');
  const cp = await call('GET', '/campaigns');
  assert.equal(cp.status, 200);
  assertContract('GET', '/campaigns', cp);
  assert.match(cp.text, /id="campaign_list"/);
  assert.doesNotMatch(cp.text, /https?:\/\/(?!127\.0\.0\.1)/, 'no external resources');
  for (const [u, ct] of [['/app.js', 'text/javascript'], ['/style.css', 'text/css'], ['/campaigns.js', 'text/javascript'], ['/common.js', 'text/javascript']]) {
    const r = await call('GET', u);
    assert.equal(r.status, 200);
    assert.ok(r.headers.get('content-type').startsWith(ct));
  }
});

test('POST /v1/performance', async () => {
  const r = await call('POST', '/v1/performance', {body: {operating_point: {rpm: 600, pitch: {amplitude_deg: 40}}}});
  assert.equal(r.status, 200);
  assertContract('POST', '/v1/performance', r);
  assert.ok(r.json.mean.thrust_n > 0);
});

test('POST /v1/performance with the table models: convergence, stall summary, time-history channels', async () => {
  const base = {operating_point: {rpm: 600, pitch: {amplitude_deg: 40}}};
  const ds = await call('POST', '/v1/performance', {body: {...base, model: {aerodynamics: 'dynamic_stall',
    dynamic_stall: {formulation: 'hgm_vortex', f_st: 'openfast', T_f0: 3}, table_angle: 'three_quarter_chord', time_history: true}}});
  assert.equal(ds.status, 200);
  assertContract('POST', '/v1/performance', ds);
  assert.equal(ds.json.convergence.periodic_solution, 'march');
  assert.ok(ds.json.convergence.periodic_converged);
  assert.ok(ds.json.convergence.periodic_revolutions >= 2);
  assert.equal(ds.json.aerodynamics.model, 'dynamic_stall');
  const st = ds.json.stall;
  assert.ok(st.separated_fraction >= 0 && st.separated_fraction <= 1);
  const f = ds.json.time_history.blade.f;
  assert.equal(f.length, 360);
  assert.equal(st.separated_fraction, f.filter((x) => x < 0.7).length / f.length);
  for (const k of ['alpha_table_deg', 'cl_circulatory', 'cl_separated', 'cl_vortex', 'reynolds', 'cm'])
    assert.equal(ds.json.time_history.blade[k].length, 360, k);
  // An inline CSV table (a symmetric half, mirrored) read at a fixed Reynolds number.
  const rows = ['alpha_deg,cl,cd'];
  for (let a = 0; a <= 180; a += 5) rows.push(`${a},${a <= 10 ? 0.1 * a : Math.sin(2 * a * Math.PI / 180)},${0.02 + Math.sin(a * Math.PI / 180)}`);
  const qs = await call('POST', '/v1/performance', {body: {...base,
    rotor: {aerofoil: {format: 'csv', reynolds: 50000, text: rows.join('\n')}, aerofoil_reynolds: 50000},
    model: {aerodynamics: 'quasi_steady_table'}}});
  assert.equal(qs.status, 200);
  assertContract('POST', '/v1/performance', qs);
  assert.equal(qs.json.convergence.periodic_solution, 'closed_form');
  assert.equal(qs.json.aerodynamics.reynolds_clamped_samples, 0);
  assert.ok(qs.json.mean.thrust_n > 0);
});

test('POST /v1/performance: blade inertia, hub_loads and DMST inflow (issue 13)', async () => {
  const body = {rotor: {blade_mass_kg: 0.04, cg_behind_pitch_axis_m: 0.004, pitch_inertia_kg_m2: 1.2e-5},
                model: {hub_loads: 'total', inflow: 'dmst', dmst_tubes: 12, time_history: true}};
  const r = await call('POST', '/v1/performance', {body});
  assert.equal(r.status, 200, r.text);
  assertContract('POST', '/v1/performance', r);
  assert.equal(r.json.hub_loads.vibration_from, 'total');
  assert.deepEqual(r.json.hub_loads.total.ctx, r.json.harmonics.ctx);
  assert.ok(r.json.hub_loads.inertial.ctx[3].amplitude > r.json.hub_loads.aerodynamic.ctx[3].amplitude);
  assert.equal(r.json.inflow.model, 'dmst');
  assert.equal(r.json.inflow.dmst_tubes, 12);
  assert.equal(r.json.time_history.inflow.y_m_s.length, 360);
  const d = await call('POST', '/v1/performance', {body: {}});
  assert.equal(d.json.hub_loads.vibration_from, 'aerodynamic');
  assert.deepEqual(d.json.hub_loads.aerodynamic.ctx, d.json.harmonics.ctx);
});

test('POST /v1/performance: a centre of gravity ahead of the pitch axis flips the inertial hub load (issue 13)', async () => {
  const blade = (xg) => ({rotor: {blade_mass_kg: 0.04, cg_behind_pitch_axis_m: xg, pitch_inertia_kg_m2: 1.2e-5}});
  const ahead = await call('POST', '/v1/performance', {body: blade(-0.004)});
  assert.equal(ahead.status, 200, ahead.text);
  assertContract('POST', '/v1/performance', ahead);
  const behind = await call('POST', '/v1/performance', {body: blade(0.004)});
  const a = ahead.json.hub_loads.inertial.ctx[3], b = behind.json.hub_loads.inertial.ctx[3];
  assert.ok(Math.abs(a.sine + b.sine) <= 1e-12 * b.amplitude, `${a.sine} vs ${b.sine}`);
  assert.ok(Math.abs(a.cosine + b.cosine) <= 1e-12 * b.amplitude);
  const far = await call('POST', '/v1/performance', {body: blade(-2.5)});
  assert.equal(far.status, 422);
  assert.equal(far.json.pointer, '/rotor/cg_behind_pitch_axis_m');
});

// A small synthetic record: 600 RPM, 4/Rev side force, once-per-revolution pulse, 2 kHz for 1 s.
function syntheticRecord() {
  const time = [], fx = [], fy = [], mz = [], pulse = [];
  for (let i = 0; i < 2000; ++i) {
    const t = i / 2000, psi = 2 * Math.PI * 10 * t;
    time.push(t);
    fx.push(-0.1 - 0.05 * Math.cos(4 * psi));
    fy.push(0.56 - 0.06 * Math.sin(4 * psi));
    mz.push(0.047);
    pulse.push((psi % (2 * Math.PI)) < 0.2 ? 1 : 0);
  }
  return {units: {time: 's', force: 'N', torque: 'N m'}, time, fx, fy, mz, pulse};
}

test('POST /v1/reductions', async () => {
  const flat = {points: [{frequency_hz: 0, magnitude: 1, phase_deg: 0}, {frequency_hz: 400, magnitude: 1, phase_deg: 0}]};
  const r = await call('POST', '/v1/reductions', {body: {record: syntheticRecord(), air: {pressure_pa: 100800, temperature_k: 291.2},
                                                         calibration: {fx: flat, fy: flat}}});
  assert.equal(r.status, 200, r.text);
  assertContract('POST', '/v1/reductions', r);
  assert.equal(r.json.revolutions, 8);  // 10 turns of samples: no edge at t = 0, none past the end
  assert.ok(Math.abs(r.json.channels.fx.harmonics[3].cosine + 0.05) < 1e-3);
  assert.equal(r.json.vibration.source, 'corrected');
});

test('POST /v1/identifications', async () => {
  const z = async (hhc) => (await call('POST', '/v1/performance', {body: {hhc}})).json.vibration;
  const runs = [];
  for (const h of [{harmonic: 3, sine_deg: 2}, {harmonic: 3, cosine_deg: 2}, {harmonic: 3, sine_deg: -2}, {harmonic: 3, cosine_deg: -2}]) {
    runs.push({hhc: [h], z: (await z([h])).z});
  }
  const r = await call('POST', '/v1/identifications', {body: {identification: {harmonics: [3], baseline: await z([]), runs}}});
  assert.equal(r.status, 200, r.text);
  assertContract('POST', '/v1/identifications', r);
  assert.deepEqual(r.json.columns, ['3s', '3c']);
  assert.ok(r.json.model.relative_difference < 0.05);
  assert.ok(r.json.single_step.reduction.j > 0.5);
});

test('POST /v1/sensitivity', async () => {
  const r = await call('POST', '/v1/sensitivity', {body: {sensitivity: {harmonics: [3], scheme: 'exact'}}});
  assert.equal(r.status, 200, r.text);
  assertContract('POST', '/v1/sensitivity', r);
});

test('POST /v1/optimisations', async () => {
  const r = await call('POST', '/v1/optimisations', {body: {optimisation: {method: 'single_step', harmonics: [3]}}});
  assert.equal(r.status, 200, r.text);
  assertContract('POST', '/v1/optimisations', r);
  assert.ok(r.json.inputs.length === 1);
});

test('POST /v1/sweeps: 202 job, progress, result; cancel', async () => {
  const small = {sweep: {harmonics: [3], amplitudes_deg: {min: 0, max: 2, count: 3}, phase_count: 4}};
  const r = await call('POST', '/v1/sweeps', {body: small});
  assert.equal(r.status, 202, r.text);
  assertContract('POST', '/v1/sweeps', r);
  assert.equal(r.headers.get('location'), '/v1/jobs/' + r.json.id);
  const done = await waitJob(svc.base, r.json.id);
  assert.equal(done.json.state, 'succeeded', done.text);
  assert.equal(done.json.progress, 1);
  assert.equal(done.json.result.status, 'completed');

  // A big sweep, cancelled while it runs (DELETE), and a finished one cannot be cancelled again.
  const big = {sweep: {harmonics: [3, 4, 5, 6], amplitudes_deg: {min: 0, max: 6, count: 30}, phase_count: 72}};
  const b = await call('POST', '/v1/sweeps', {body: big});
  assert.equal(b.status, 202);
  const c = await call('DELETE', '/v1/jobs/' + b.json.id);
  assert.equal(c.status, 202);
  assertContract('DELETE', '/v1/jobs/{id}', c);
  const ended = await waitJob(svc.base, b.json.id);
  assert.equal(ended.json.state, 'cancelled');
  const again = await call('POST', `/v1/jobs/${b.json.id}/cancel`);
  assert.equal(again.status, 409);
  assertContract('POST', '/v1/jobs/{id}/cancel', again);
  assert.equal(again.json.code, 'job_finished');
});

test('POST /v1/campaign-simulations: 202 job, progress, result; field errors; cancel', async () => {
  const plant = {operating_point: {rpm: 600, pitch: {amplitude_deg: 40}}, model: {steps_per_revolution: 180}};
  const r = await call('POST', '/v1/campaign-simulations', {body: {plant, controller: {identification: 'kalman', max_iterations: 3}}});
  assert.equal(r.status, 202, r.text);
  assertContract('POST', '/v1/campaign-simulations', r);
  assert.equal(r.headers.get('location'), '/v1/jobs/' + r.json.id);
  assert.equal(r.json.kind, 'campaign_simulation');
  const done = await waitJob(svc.base, r.json.id);
  assert.equal(done.json.state, 'succeeded', done.text);
  assertContract('GET', '/v1/jobs/{id}', done);
  assert.equal(done.json.progress, 1);
  const c = done.json.result.campaign;
  // The plant as the controller model, no noise: the first cam gets V down by 90 %.
  assert.equal(c.runs[0].kind, 'baseline');
  assert.equal(c.totals.cams_to_v_reduction['90'], 1);

  // Bad settings: 422 at the field, nothing queued.
  for (const [body, pointer] of [
    [{plant, controller: {identification: 'rls', forgetting_factor: 1.5}}, '/controller/forgetting_factor'],
    [{plant, rig: {measurement_sd: -1e-4}}, '/rig/measurement_sd'],
    [{plant, controller: {identification: 'pid'}}, '/controller/identification'],
  ]) {
    const e = await call('POST', '/v1/campaign-simulations', {body});
    assert.equal(e.status, 422, e.text);
    assertContract('POST', '/v1/campaign-simulations', e);
    assert.equal(e.json.pointer, pointer);
  }

  // Many seeds, cancelled while they run: the job ends cancelled.
  const big = {plant, rig: {measurement_sd: 7e-4, cam_error_deg: 0.1}, seeds: {count: 500}};
  const b = await call('POST', '/v1/campaign-simulations', {body: big});
  assert.equal(b.status, 202);
  // It reports its progress while it runs (the seeds finished so far).
  let running;
  for (let i = 0; i < 600; ++i) {
    running = await call('GET', '/v1/jobs/' + b.json.id);
    if (running.json.progress > 0) break;
    await new Promise((ok) => setTimeout(ok, 100));
  }
  assert.equal(running.json.state, 'running', running.text);
  assert.ok(running.json.progress > 0 && running.json.progress < 1, running.text);
  const x = await call('DELETE', '/v1/jobs/' + b.json.id);
  assert.equal(x.status, 202);
  const ended = await waitJob(svc.base, b.json.id);
  assert.equal(ended.json.state, 'cancelled');
  assertContract('GET', '/v1/jobs/{id}', ended);
});

test('cams: preview, create (201 + Location), get, files, list newest first with paging', async () => {
  const p = await call('POST', '/v1/cam-previews', {body: smallCam});
  assert.equal(p.status, 200, p.text);
  assertContract('POST', '/v1/cam-previews', p);
  assert.match(p.json.preview_svg, /<svg/);

  const ids = [];
  for (let i = 0; i < 2; ++i) {
    const r = await call('POST', '/v1/cams', {body: smallCam});
    assert.equal(r.status, 201, r.text);
    assertContract('POST', '/v1/cams', r);
    assert.equal(r.headers.get('location'), '/v1/cams/' + r.json.id);
    ids.push(r.json.id);
  }
  const g = await call('GET', '/v1/cams/' + ids[0]);
  assert.equal(g.status, 200);
  assertContract('GET', '/v1/cams/{id}', g);
  assert.ok(Array.isArray(g.json.manifest.checks));
  // Pin and groove loads (issue 13) in the stored manifest, with the contact pressure check.
  assert.equal(g.json.manifest.loads.per_azimuth.azimuth_deg.length, 360);
  assert.ok(g.json.manifest.loads.peak.contact_pressure_mpa > 0);
  assert.ok(g.json.manifest.checks.some((c) => c.name === 'contact_pressure' && c.limit === 40));

  const stl = await call('GET', `/v1/cams/${ids[0]}/cam.stl`);
  assert.equal(stl.status, 200);
  assertContract('GET', '/v1/cams/{id}/cam.stl', stl);
  assert.match(stl.headers.get('content-disposition'), /^attachment; filename="cam-.*\.stl"$/);
  const triangles = stl.bytes.readUInt32LE(80);
  assert.equal(stl.bytes.length, 84 + 50 * triangles);
  for (const [f, ct, disp] of [['cam.dxf', 'image/vnd.dxf', 'attachment'], ['preview.svg', 'image/svg+xml', 'inline'],
                               ['departure.svg', 'image/svg+xml', 'inline']]) {
    const r = await call('GET', `/v1/cams/${ids[0]}/${f}`);
    assert.equal(r.status, 200);
    assertContract('GET', `/v1/cams/{id}/${f}`, r);
    assert.equal(r.headers.get('content-type'), ct);
    assert.ok(r.headers.get('content-disposition').startsWith(disp));
    assert.ok(r.bytes.length > 100);
  }

  const l1 = await call('GET', '/v1/cams?limit=1');
  assert.equal(l1.status, 200);
  assertContract('GET', '/v1/cams', l1);
  assert.equal(l1.json.items[0].id, ids[1], 'newest first');
  assert.ok(l1.json.next_cursor);
  const l2 = await call('GET', '/v1/cams?limit=1&cursor=' + l1.json.next_cursor);
  assertContract('GET', '/v1/cams', l2);
  assert.equal(l2.json.items[0].id, ids[0]);
});

// Issue 11: the stored cam's 3MF, stamped with its id and time: a zip holding 3D/3dmodel.model with the STL's
// triangles, in millimetres, PA12, counted in the cam's files and the manifest.
test('cams: the 3MF package (model/3mf) holds the STL\'s mesh and the stored cam\'s id and time', async () => {
  const r = await call('POST', '/v1/cams', {body: smallCam});
  assert.equal(r.status, 201, r.text);
  assertContract('POST', '/v1/cams', r);
  const {id, created_at: createdAt, links, manifest} = r.json;
  assert.equal(links['3mf'], `/v1/cams/${id}/cam.3mf`);
  assert.equal(manifest.files['3mf'], 'cam.3mf');
  const g = await call('GET', '/v1/cams/' + id);
  assertContract('GET', '/v1/cams/{id}', g);
  assert.equal(g.json.links['3mf'], links['3mf']);
  const listed = await call('GET', '/v1/cams?limit=1');
  assert.equal(listed.json.items[0].links['3mf'], links['3mf']);

  const f = await call('GET', links['3mf']);
  assert.equal(f.status, 200);
  assertContract('GET', '/v1/cams/{id}/cam.3mf', f);
  assert.equal(f.headers.get('content-type'), 'model/3mf');
  assert.equal(f.headers.get('content-disposition'), `attachment; filename="cam-${id}-cam.3mf"`);
  const zip = readZip(f.bytes);
  assert.ok(zip.has('3D/3dmodel.model'), [...zip.keys()].join(', '));
  assert.ok(zip.has('[Content_Types].xml') && zip.has('_rels/.rels'), [...zip.keys()].join(', '));
  const model = zip.get('3D/3dmodel.model').toString('utf8');
  const stl = (await call('GET', links.stl)).bytes;
  const triangles = stl.readUInt32LE(80);
  assert.equal((model.match(/<triangle\s/g) || []).length, triangles, 'the STL\'s triangle count');
  assert.equal(triangles, manifest.geometry.mesh.triangles);
  assert.match(model, /<model[^>]*\sunit="millimeter"/);
  assert.match(model, /name="PA12"/);
  assert.ok(model.includes(`request_id=${id}`), 'the description names the stored cam');
  assert.ok(model.includes(`partnumber="${id}"`), 'the part number is the cam\'s id');
  assert.ok(model.includes(createdAt.slice(0, 19)), `the creation date ${createdAt}`);

  const ghost = await call('GET', '/v1/cams/01M9S5EW45V5B7M7RQ88JDR50T/cam.3mf');
  assert.equal(ghost.status, 404);
  assertContract('GET', '/v1/cams/{id}/cam.3mf', ghost);
});

// Issue 13: the pitch-pin and groove loads plot, drawn from the stored manifest: the same SVG `cyclo cam` writes.
test('cams: loads.svg is drawn from the stored manifest and is the command line\'s loads.svg', async () => {
  const r = await call('POST', '/v1/cams', {body: smallCam});
  assert.equal(r.status, 201, r.text);
  const {id, links} = r.json;
  assert.equal(links.loads, `/v1/cams/${id}/loads.svg`);
  const f = await call('GET', links.loads);
  assert.equal(f.status, 200, f.text);
  assertContract('GET', '/v1/cams/{id}/loads.svg', f);
  assert.equal(f.headers.get('content-type'), 'image/svg+xml');
  assert.equal(f.headers.get('content-disposition'), `inline; filename="cam-${id}-loads.svg"`);
  const dir = tempDir('cyclo-loads-');
  execFileSync(path.join(BIN, 'cyclo'), ['cam', '-', '--out', dir, '--quiet'], {input: JSON.stringify(smallCam)});
  assert.equal(f.bytes.toString('utf8'), fs.readFileSync(path.join(dir, 'loads.svg'), 'utf8'));
  fs.rmSync(dir, {recursive: true, force: true});
  const ghost = await call('GET', '/v1/cams/01M9S5EW45V5B7M7RQ88JDR50T/loads.svg');
  assert.equal(ghost.status, 404);
  assertContract('GET', '/v1/cams/{id}/loads.svg', ghost);
});

// Issue 11: a cam's label and notes, stored with it, listed, edited with PATCH; they are not part of its request
// (the 3MF's request hash is that of the request without them) and a bad one stores or changes nothing.
test('cams: label and notes on create, get and list; PATCH edits only them; bad ones refused storing nothing', async () => {
  const label = '3/Rev 2.15 deg at 9.1 deg, rig A \u2014 \u00e9t\u00e9';
  const notes = 'printed 2 Dec\n\tshimmed 0.1 mm';
  const r = await call('POST', '/v1/cams', {body: {...smallCam, label, notes}});
  assert.equal(r.status, 201, r.text);
  assertContract('POST', '/v1/cams', r);
  const {id} = r.json;
  assert.equal(r.json.label, label);
  assert.equal(r.json.notes, notes);
  assert.equal(r.json.manifest.inputs.request.label, undefined, 'the label is not in the cut request');
  const plain = await call('POST', '/v1/cams', {body: smallCam});
  assert.equal(plain.json.label, null);
  assert.equal(plain.json.notes, null);
  assert.deepEqual(plain.json.manifest.inputs.request, r.json.manifest.inputs.request);
  const hash = async (camId) => readZip((await call('GET', `/v1/cams/${camId}/cam.3mf`)).bytes).get('3D/3dmodel.model')
    .toString('utf8').match(/request_sha256=([0-9a-f]{64})/)[1];
  assert.equal(await hash(id), await hash(plain.json.id), 'the same request hash with and without a label');

  const g = await call('GET', '/v1/cams/' + id);
  assertContract('GET', '/v1/cams/{id}', g);
  assert.equal(g.json.label, label);
  assert.equal(g.json.notes, notes);
  const listed = await call('GET', '/v1/cams?limit=2');
  assertContract('GET', '/v1/cams', listed);
  assert.deepEqual(listed.json.items.map((c) => [c.id, c.label]), [[plain.json.id, null], [id, label]]);

  // PATCH: only the members given change; null or "" clears; the manifest and files stay.
  const stl = (await call('GET', `/v1/cams/${id}/cam.stl`)).bytes;
  const p1 = await call('PATCH', '/v1/cams/' + id, {body: {label: 'rig B'}});
  assert.equal(p1.status, 200, p1.text);
  assertContract('PATCH', '/v1/cams/{id}', p1);
  assert.equal(p1.json.label, 'rig B');
  assert.equal(p1.json.notes, notes);
  assert.deepEqual(p1.json.manifest, g.json.manifest);
  const p2 = await call('PATCH', '/v1/cams/' + id, {body: {notes: null}});
  assert.equal(p2.status, 200, p2.text);
  assert.equal(p2.json.notes, null);
  assert.equal(p2.json.label, 'rig B');
  const p3 = await call('PATCH', '/v1/cams/' + id, {body: {label: '', notes: 'n'.repeat(4000)}});
  assert.equal(p3.status, 200, p3.text);
  assert.equal(p3.json.label, null);
  assert.equal(p3.json.notes.length, 4000);
  assert.ok((await call('GET', `/v1/cams/${id}/cam.stl`)).bytes.equals(stl), 'the files never change');
  assert.equal((await call('GET', '/v1/cams/' + id)).json.notes.length, 4000);

  // Refused: each a field error (pointer, expected, given) that stores or changes nothing.
  const before = (await call('GET', '/v1/cams?limit=100')).json.items.length;
  const bad = [
    [{label: 'x'.repeat(121)}, '/label', 'invalid_value', /121 characters/],
    [{label: 'rig\u0007A'}, '/label', 'invalid_value', /U\+0007/],
    [{label: 'a\rb'}, '/label', 'invalid_value', /U\+000D/],
    [{label: 'a\u0085b'}, '/label', 'invalid_value', /U\+0085/],
    [{label: 42}, '/label', 'wrong_type', /42/],
    [{notes: 'n'.repeat(4001)}, '/notes', 'invalid_value', /4001 characters/],
  ];
  for (const [extra, pointer, code, given] of bad) {
    const e = await call('POST', '/v1/cams', {body: {...smallCam, ...extra}});
    assert.equal(e.status, 422, e.text);
    assertContract('POST', '/v1/cams', e);
    const err = e.json.errors[0];
    assert.equal(err.pointer, pointer, e.text);
    assert.equal(err.code, code, e.text);
    assert.match(err.expected, /at most (120|4000) characters/);
    assert.match(err.got, given);
    const pe = await call('PATCH', '/v1/cams/' + id, {body: extra});
    assert.equal(pe.status, 422, pe.text);
    assertContract('PATCH', '/v1/cams/{id}', pe);
    assert.equal(pe.json.errors[0].pointer, pointer);
  }
  assert.equal((await call('GET', '/v1/cams?limit=100')).json.items.length, before, 'no refused cam was stored');
  const unchanged = (await call('GET', '/v1/cams/' + id)).json;
  assert.equal(unchanged.label, null);
  assert.equal(unchanged.notes.length, 4000);
  for (const [body, pointer, code] of [[{stl: 'x'}, '/stl', 'unknown_field'], [{}, '/label', 'missing_field'],
                                       [{manifest: {}, label: 'x'}, '/manifest', 'unknown_field']]) {
    const e = await call('PATCH', '/v1/cams/' + id, {body});
    assert.equal(e.status, 422, e.text);
    assert.equal(e.json.errors[0].pointer, pointer);
    assert.equal(e.json.errors[0].code, code);
  }
  assert.equal((await call('GET', '/v1/cams/' + id)).json.label, null);
  const ghost = await call('PATCH', '/v1/cams/01M9S5EW45V5B7M7RQ88JDR50T', {body: {label: 'x'}});
  assert.equal(ghost.status, 404);
  assertContract('PATCH', '/v1/cams/{id}', ghost);
  const badId = await call('PATCH', '/v1/cams/nope', {body: {label: 'x'}});
  assert.equal(badId.status, 400);
});

// Issue 14 item 4: aerofoils stored by name (CSV, AeroDyn or JSON arrays), listed, read, plotted, and named as
// rotor.aerofoil in operations; a taken name is 409 and a bad table 422 naming its line, storing nothing.
test('aerofoils: stored by name, 409 on a taken name, bad tables 422 naming the line, polar.svg, used by name', async () => {
  const csv = fs.readFileSync(path.join(SOURCE, 'optimiser/rotor/data/naca0018_re040000.csv'), 'utf8');
  const dat = fs.readFileSync(path.join(SOURCE, 'tests/data/ua/naca0018_re040000.dat'), 'utf8');
  const a = await call('POST', '/v1/aerofoils', {body: {name: 'n18-csv', description: 'Sheldahl and Klimas, Re 40 000', format: 'csv', reynolds: 40000, text: csv}});
  assert.equal(a.status, 201, a.text);
  assertContract('POST', '/v1/aerofoils', a);
  assert.equal(a.headers.get('location'), '/v1/aerofoils/n18-csv');
  assert.equal(a.json.summary.tables.length, 1);
  assert.equal(a.json.summary.tables[0].reynolds, 40000);
  assert.equal(a.json.summary.tables[0].alpha_min_deg, -180, 'the half table mirrored to the full circle');
  assert.equal(a.json.summary.tables[0].alpha_max_deg, 180);
  const d = await call('POST', '/v1/aerofoils', {body: {name: 'n18-dat', format: 'aerodyn', text: dat}});
  assert.equal(d.status, 201, d.text);
  assertContract('POST', '/v1/aerofoils', d);
  // JSON arrays, two Reynolds numbers: a flat plate-like linear lift over a symmetric half circle.
  const alpha = [0, 10, 20, 30, 60, 90, 120, 150, 170, 180];
  const table = (re, k) => ({reynolds: re, alpha_deg: alpha, cl: alpha.map((x) => (x === 0 || x === 180 ? 0 : k * Math.sin(2 * x * Math.PI / 180))),
                             cd: alpha.map((x) => 0.02 + 1.8 * Math.sin(x * Math.PI / 180) ** 2), cm: alpha.map(() => 0)});
  const j = await call('POST', '/v1/aerofoils', {body: {name: 'plate', format: 'json', tables: [table(80000, 1.0), table(20000, 0.8)]}});
  assert.equal(j.status, 201, j.text);
  assertContract('POST', '/v1/aerofoils', j);
  assert.deepEqual(j.json.summary.tables.map((t) => t.reynolds), [20000, 80000], 'sorted by Reynolds number');
  assert.ok(j.json.summary.tables.every((t) => t.has_cm));

  const taken = await call('POST', '/v1/aerofoils', {body: {name: 'n18-csv', format: 'csv', reynolds: 40000, text: csv}});
  assert.equal(taken.status, 409);
  assertContract('POST', '/v1/aerofoils', taken);
  assert.equal(taken.json.code, 'name_taken');

  // Bad tables: 422 naming the line (text) or the row (arrays); nothing stored under their names.
  const lines = csv.split('\n');
  const row = lines.findIndex((l) => /^\s*10(\.0*)?\s*,/.test(l));
  assert.ok(row > 0, 'the 10 deg row');
  const swapped = [...lines];
  [swapped[row], swapped[row + 1]] = [swapped[row + 1], swapped[row]];
  const nan = [...lines];
  nan[row] = nan[row].replace(/,[^,]*$/, ',nan');
  for (const [name, body, pointer, re] of [
    ['bad-order', {format: 'csv', reynolds: 40000, text: swapped.join('\n')}, '/text', new RegExp(`line (${row + 1}|${row + 2})\\b`)],
    ['bad-nan', {format: 'csv', reynolds: 40000, text: nan.join('\n')}, '/text', new RegExp(`line ${row + 1}\\b`)],
    ['bad-gap', {format: 'json', tables: [{reynolds: 1e5, alpha_deg: [0, 90, 180], cl: [0, 1, 0], cd: [0.1, 1, 0.1]}]}, '/tables/0/alpha_deg/1', /row 1/],
    ['bad-length', {format: 'json', tables: [{reynolds: 1e5, alpha_deg: [0, 20, 180], cl: [0, 1], cd: [0.1, 1, 0.1]}]}, '/tables/0/cl', /2 values/],
    ['bad-re', {format: 'csv', reynolds: 0, text: csv}, '/reynolds', /./],
  ]) {
    const r = await call('POST', '/v1/aerofoils', {body: {name, ...body}});
    assert.equal(r.status, 422, `${name}: ${r.text}`);
    assertContract('POST', '/v1/aerofoils', r);
    assert.equal(r.json.pointer, pointer, `${name}: ${r.text}`);
    assert.match(r.json.detail + ' ' + JSON.stringify(r.json.errors ?? ''), re, `${name}: ${r.text}`);
    const g = await call('GET', '/v1/aerofoils/' + name);
    assert.equal(g.status, 404, `${name} stored nothing`);
  }
  const badName = await call('POST', '/v1/aerofoils', {body: {name: '../x', format: 'csv', reynolds: 40000, text: csv}});
  assert.equal(badName.status, 422);
  assert.equal(badName.json.pointer, '/name');

  const l = await call('GET', '/v1/aerofoils?limit=2');
  assert.equal(l.status, 200);
  assertContract('GET', '/v1/aerofoils', l);
  assert.deepEqual(l.json.items.map((i) => i.name), ['plate', 'n18-dat'], 'newest first');
  const g = await call('GET', '/v1/aerofoils/n18-csv');
  assert.equal(g.status, 200);
  assertContract('GET', '/v1/aerofoils/{name}', g);
  assert.match(g.json.aerodyn, /NumTabs/);
  assert.equal((await call('GET', '/v1/aerofoils/nowhere')).status, 404);

  const svg = await call('GET', '/v1/aerofoils/plate/polar.svg');
  assert.equal(svg.status, 200);
  assertContract('GET', '/v1/aerofoils/{name}/polar.svg', svg);
  assert.equal(svg.headers.get('content-type'), 'image/svg+xml');
  for (const q of ['cl', 'cd', 'cm']) assert.match(svg.text, new RegExp(`<g class="panel" data-quantity="${q}">`));
  assert.equal((svg.text.match(/<polyline class="curve" data-reynolds="20000"/g) || []).length, 3, 'one curve per panel at Re 20 000');
  assert.equal((svg.text.match(/<polyline class="curve" data-reynolds="80000"/g) || []).length, 3);
  for (const label of ['C_L (-)', 'C_D (-)', 'C_M, quarter chord, nose up (-)', 'angle of attack alpha (deg)', 'Re = 20000', 'Re = 80000'])
    assert.ok(svg.text.includes(label), label);

  // rotor.aerofoil as a stored name: the same answer as the table given inline.
  const model = {aerodynamics: 'quasi_steady_table'};
  const byName = await call('POST', '/v1/performance', {body: {rotor: {aerofoil: 'n18-csv'}, model}});
  assert.equal(byName.status, 200, byName.text);
  assertContract('POST', '/v1/performance', byName);
  const inline = await call('POST', '/v1/performance', {body: {rotor: {aerofoil: {format: 'csv', reynolds: 40000, text: csv}}, model}});
  assert.equal(inline.status, 200, inline.text);
  assert.equal(byName.json.mean.ct, inline.json.mean.ct);
  assert.equal(byName.json.mean.cp, inline.json.mean.cp);
  const other = await call('POST', '/v1/performance', {body: {rotor: {aerofoil: 'plate'}, model}});
  assert.equal(other.status, 200, other.text);
  assert.notEqual(other.json.mean.ct, byName.json.mean.ct, 'a different table gives a different rotor');
  const sens = await call('POST', '/v1/sensitivity', {body: {rotor: {aerofoil: 'n18-dat'}, model, sensitivity: {harmonics: [3]}}});
  assert.equal(sens.status, 200, sens.text);
  const missing = await call('POST', '/v1/performance', {body: {rotor: {aerofoil: 'nowhere'}, model}});
  assert.equal(missing.status, 422);
  assertContract('POST', '/v1/performance', missing);
  assert.equal(missing.json.pointer, '/rotor/aerofoil');
  assert.match(missing.json.detail ?? missing.text, /no aerofoil of that name/);
});

// Issue 14 item 7: the aerofoil on its own, over HTTP as in the CLI; a stored aerofoil by name.
test('POST /v1/aerofoil-responses: the sinusoidal shorthand and a CSV time series, states per sample', async () => {
  const r = await call('POST', '/v1/aerofoil-responses', {body: {sinusoidal: {mean_deg: 10, amplitude_deg: 10, cycles: 2, steps_per_cycle: 72}}});
  assert.equal(r.status, 200, r.text);
  assertContract('POST', '/v1/aerofoil-responses', r);
  assert.equal(r.json.samples, 144);
  for (const k of ['cl', 'cd', 'cm', 'f', 'x1_rad', 'x4_f', 'alpha_e_deg']) assert.equal(r.json.series[k].length, 144, k);
  assert.ok(r.json.series.f.every((f) => f >= 0 && f <= 1));
  const csv = 'time_s,alpha_deg,speed_m_s,pitch_rate_deg_s\n0,0,6.8,0\n0.01,2,6.8,200\n0.02,4,6.8,200\n';
  const q = await call('POST', '/v1/aerofoil-responses', {body: {aerodynamics: 'quasi_steady_table', aerofoil: 'n18-csv', time_series: {csv}}});
  assert.equal(q.status, 200, q.text);
  assertContract('POST', '/v1/aerofoil-responses', q);
  assert.equal(q.json.aerofoil, 'n18-csv');
  assert.equal(q.json.series.cl[0], 0, 'a symmetric section at zero incidence');
  const bad = await call('POST', '/v1/aerofoil-responses', {body: {time_series: {csv: csv.replace('0.02,4', '0.005,4')}}});
  assert.equal(bad.status, 422);
  assertContract('POST', '/v1/aerofoil-responses', bad);
  assert.equal(bad.json.pointer, '/time_series/time_s/2');
});

// Issue 14 item 3: the dynamic-stall parameters the model used, against OpenFAST's for the same table
// (tests/data/ua/README.md, printed to 5 decimals) and a least-squares line computed here over the table's rows.
const lsq = (xs, ys) => {
  const n = xs.length, mx = xs.reduce((a, b) => a + b, 0) / n, my = ys.reduce((a, b) => a + b, 0) / n;
  let sxy = 0, sxx = 0;
  xs.forEach((x, i) => { sxy += (x - mx) * (ys[i] - my); sxx += (x - mx) ** 2; });
  const slope = sxy / sxx;
  return {slope, intercept: my - slope * mx};
};
const RAD = Math.PI / 180;
// The middle 60 % of [alpha_lower, alpha_upper] (table rows, deg), C_d0 the least C_D within 20 deg: the C_L
// line's slope and the C_n line's zero (C_n = C_L cos alpha + (C_D - C_d0) sin alpha).
function attachedLines(rows, lower, upper) {
  const cd0 = Math.min(...rows.filter((r) => Math.abs(r[0]) <= 20).map((r) => r[2]));
  const lo = lower + 0.2 * (upper - lower), hi = upper - 0.2 * (upper - lower);
  const fit = rows.filter((r) => r[0] >= lo - 1e-9 && r[0] <= hi + 1e-9);
  const a = fit.map((r) => r[0] * RAD);
  const cl = lsq(a, fit.map((r) => r[1]));
  const cn = lsq(a, fit.map((r) => r[1] * Math.cos(r[0] * RAD) + (r[2] - cd0) * Math.sin(r[0] * RAD)));
  return {points: fit.length, cd0, liftSlope: cl.slope, alpha0Deg: -cn.intercept / cn.slope / RAD};
}

test('dynamic stall: the parameters derived from the table are reported, as OpenFAST derives them and as a least-squares line over the table gives them', async () => {
  const r = await call('POST', '/v1/performance', {body: {model: {aerodynamics: 'dynamic_stall', dynamic_stall: {T_f0: 2.5}}}});
  assert.equal(r.status, 200, r.text);
  assertContract('POST', '/v1/performance', r);
  const p = r.json.aerodynamics.dynamic_stall_parameters;
  assert.deepEqual([p.formulation, p.f_st, p.separation_on, p.T_f0, p.T_p, p.T_V0, p.T_VL], ['hgm', 'monotone', 'cl', 2.5, 1.7, 6, 11]);
  assert.deepEqual(p.tables.map((t) => t.reynolds), [10000, 20000, 40000, 80000, 160000]);
  // The README's caveat: the 10,000 table's lift slope is not positive, so dynamic stall leaves it out.
  assert.equal(p.tables[0].usable, false);
  assert.match(p.tables[0].reason, /lift slope/);
  const t40 = p.tables[2];
  // OpenFAST v4.0.5 (UAMod 4) on the same table: alpha0 0, C_lalpha 5.36288, C_nalpha 5.36217, alpha1 5.56164,
  // Cn1 0.43563, alphaUpper 2.5 deg, Cd0 0.0214 (5 decimals printed: within 5e-6).
  const PRINTED = 5e-6;
  for (const [k, v] of [['alpha_0_deg', 0], ['lift_slope_per_rad', 5.36288], ['normal_force_slope_per_rad', 5.36217], ['alpha_1_deg', 5.56164],
                        ['alpha_2_deg', -5.56164], ['cn1', 0.43563], ['cn2', -0.43563], ['alpha_upper_deg', 2.5], ['alpha_lower_deg', -2.5], ['cd0', 0.0214]]) {
    assert.ok(Math.abs(t40[k] - v) <= PRINTED, `${k}: ${t40[k]} vs OpenFAST's ${v}`);
  }
  // The same two from the table file itself (a symmetric half, mirrored), fitted here.
  const half = fs.readFileSync(path.join(SOURCE, 'optimiser/rotor/data/naca0018_re040000.csv'), 'utf8').split('\n')
    .filter((l) => /^[-\d.]/.test(l)).map((l) => l.split(',').map(Number));
  const rows = [...half.filter((x) => x[0] > 0).map(([a, cl, cd]) => [-a, -cl, cd]).reverse(), ...half];
  const mine = attachedLines(rows, t40.alpha_lower_deg, t40.alpha_upper_deg);
  assert.ok(mine.points >= 2);
  assert.ok(Math.abs(mine.liftSlope - t40.lift_slope_per_rad) <= 1e-9 * mine.liftSlope, `${mine.liftSlope} vs ${t40.lift_slope_per_rad}`);
  assert.ok(Math.abs(mine.alpha0Deg - t40.alpha_0_deg) <= 1e-9, `${mine.alpha0Deg} vs ${t40.alpha_0_deg}`);
  assert.equal(mine.cd0, t40.cd0);
  // f_st at the table's angles: Kirchhoff's inversion of the table there (hgm: f_st = (2 sqrt(r) - 1)^2,
  // r = C_L / (C_L,alpha (alpha - alpha_0)), r clamped at 1/4, at most 1), 0 from the monotone zero on.
  const sep = t40.separation;
  assert.equal(sep.alpha_deg.length, sep.f_st.length);
  let inverted = 0;
  sep.alpha_deg.forEach((a, i) => {
    assert.ok(sep.f_st[i] >= 0 && sep.f_st[i] <= 1, `f_st(${a}) = ${sep.f_st[i]}`);
    if (a >= t40.f_st_zero_upper_deg || a <= t40.f_st_zero_lower_deg) { assert.equal(sep.f_st[i], 0, `f_st(${a})`); return; }
    const row = rows.find((x) => Math.abs(x[0] - a) < 1e-9);
    if (!row || Math.abs(a - t40.alpha_0_deg) < 0.5) return;
    const ratio = Math.min(1, Math.max(0.25, row[1] / (t40.lift_slope_per_rad * (a - t40.alpha_0_deg) * RAD)));
    assert.ok(Math.abs(sep.f_st[i] - (2 * Math.sqrt(ratio) - 1) ** 2) <= 1e-12, `f_st(${a}) = ${sep.f_st[i]}, Kirchhoff ${(2 * Math.sqrt(ratio) - 1) ** 2}`);
    ++inverted;
  });
  assert.ok(inverted >= 10, `${inverted} table angles checked`);

  // A cambered table exactly linear near its zero lift (C_L = 2 pi (alpha - alpha_0), alpha_0 = -2 deg, over
  // -12..8 deg), through the aerofoil-response: the C_L line's slope is 2 pi, the C_n line's zero -2 deg
  // within what the cos(alpha) factor of C_n moves it (under 0.01 deg over the fit's few degrees), and both
  // equal the least-squares lines computed here.
  const A0 = -2, table = [];
  for (let a = -180; a <= 180; a += (Math.abs(a) < 30 ? 1 : 5)) {
    const d = a - A0;
    const cl = Math.abs(d) <= 10 ? 2 * Math.PI * d * RAD : Math.sign(d) * 0.9 * Math.sin(2 * a * RAD) + (Math.abs(a) < 90 ? Math.sign(d) * 0.3 : 0);
    const cd = Math.abs(d) <= 10 ? 0.01 + 1e-5 * d * d : 0.05 + 1.7 * Math.sin(a * RAD) ** 2;
    table.push([a, cl, cd]);
  }
  const csv = 'alpha_deg,cl,cd\n' + table.map((x) => x.join(',')).join('\n') + '\n';
  const q = await call('POST', '/v1/aerofoil-responses', {body: {aerofoil: {format: 'csv', reynolds: 50000, name: 'linear', text: csv},
                                                                 sinusoidal: {mean_deg: 0, amplitude_deg: 5, cycles: 1, steps_per_cycle: 72}}});
  assert.equal(q.status, 200, q.text);
  assertContract('POST', '/v1/aerofoil-responses', q);
  const [lin] = q.json.dynamic_stall_parameters.tables;
  assert.ok(lin.usable);
  assert.ok(Math.abs(lin.lift_slope_per_rad - 2 * Math.PI) <= 1e-9, String(lin.lift_slope_per_rad));
  assert.ok(Math.abs(lin.alpha_0_deg - A0) < 0.01, String(lin.alpha_0_deg));
  const ours = attachedLines(table, lin.alpha_lower_deg, lin.alpha_upper_deg);
  assert.ok(Math.abs(ours.alpha0Deg - lin.alpha_0_deg) <= 1e-9, `${ours.alpha0Deg} vs ${lin.alpha_0_deg}`);
  assert.ok(Math.abs(ours.liftSlope - lin.lift_slope_per_rad) <= 1e-9);
  // Only dynamic stall reports them.
  const qs = await call('POST', '/v1/performance', {body: {model: {aerodynamics: 'quasi_steady_table'}}});
  assert.equal(qs.json.aerodynamics.dynamic_stall_parameters, undefined);
});

// The vortex model with a small march (60 steps of 6 deg, 2-3 revolutions: well under a second).
const vortexCase = (v = {}, rpm = 600) => ({operating_point: {rpm, pitch: {amplitude_deg: 30}},
  model: {aerodynamics: 'vortex', vortex: {steps_per_revolution: 60, min_revolutions: 2, max_revolutions: 3, average_revolutions: 1, ...v}}});

test('the vortex model: synchronous, as a performance job with progress and flow pictures, a cancel that stops the march', async () => {
  const sb = vortexCase({flow_frames: 2});
  sb.model.time_history = true;
  const s = await call('POST', '/v1/performance', {body: sb});
  assert.equal(s.status, 200, s.text.slice(0, 300));
  assertContract('POST', '/v1/performance', s);
  assert.equal(s.json.aerodynamics.model, 'vortex');
  assert.equal(s.json.inflow.model, 'none', 'the vortex model takes inflow "none" when none is given');
  assert.ok(s.json.aerodynamics.free_vortices > 0);
  assert.ok(s.json.aerodynamics.lev_fraction >= 0 && s.json.aerodynamics.lev_fraction <= 1);
  assert.equal(s.json.time_history.blade.lev.length, 360);
  assert.equal(s.json.flow.svg.length, 2, 'a synchronous answer holds the SVG text');
  assert.match(s.json.flow.svg[0], /<svg[\s\S]*<\/svg>/);

  // As a job: progress, the result with links to each frame, each frame served as SVG.
  const j = await call('POST', '/v1/performance', {body: vortexCase({flow_frames: 3}), headers: {Prefer: 'respond-async'}});
  assert.equal(j.status, 202, j.text);
  assertContract('POST', '/v1/performance', j);
  assert.equal(j.json.kind, 'performance');
  assert.equal(j.headers.get('preference-applied'), 'respond-async');
  const done = await waitJob(svc.base, j.json.id);
  assert.equal(done.json.state, 'succeeded', done.text.slice(0, 300));
  assert.equal(done.json.progress, 1);
  const flow = done.json.result.flow;
  assert.equal(flow.frames, 3);
  assert.equal(flow.svg, undefined, 'a job result links its frames');
  assert.deepEqual(flow.links, [0, 1, 2].map((k) => `/v1/jobs/${j.json.id}/flow/${k}.svg`));
  for (const link of flow.links) {
    const f = await call('GET', link);
    assert.equal(f.status, 200);
    assertContract('GET', '/v1/jobs/{id}/flow/{frame}', f);
    assert.ok(f.headers.get('content-type').startsWith('image/svg+xml'));
    assert.match(f.text, /^<\?xml|^<svg/);
  }
  for (const bad of ['3.svg', 'x.svg', '0.png']) {
    const f = await call('GET', `/v1/jobs/${j.json.id}/flow/${bad}`);
    assert.equal(f.status, 404, bad);
    assertContract('GET', '/v1/jobs/{id}/flow/{frame}', f);
  }
  // The synchronous document and the job's result: the same members (the frames as links).
  const sync = await call('POST', '/v1/performance', {body: vortexCase({flow_frames: 3})});
  assert.deepEqual(Object.keys(done.json.result).sort(), Object.keys(sync.json).sort());
  assert.equal(done.json.result.mean.ct, sync.json.mean.ct, 'the march is deterministic');

  // A long march (180 steps, 50 to 100 revolutions), cancelled while it runs: it stops
  // within a revolution, long before its end.
  const long = await call('POST', '/v1/performance', {body: {operating_point: {rpm: 600, pitch: {amplitude_deg: 40}},
    model: {aerodynamics: 'vortex', vortex: {min_revolutions: 50, max_revolutions: 100}}}, headers: {Prefer: 'respond-async'}});
  assert.equal(long.status, 202, long.text);
  for (let t = 0; t < 200; ++t) {  // until the march has begun
    const g = await call('GET', '/v1/jobs/' + long.json.id);
    if (g.json.state === 'running' && g.json.progress > 0) break;
    await new Promise((ok) => setTimeout(ok, 100));
  }
  const t0 = Date.now();
  const c = await call('DELETE', '/v1/jobs/' + long.json.id);
  assert.equal(c.status, 202);
  const ended = await waitJob(svc.base, long.json.id, {timeoutMs: 60000});
  assert.equal(ended.json.state, 'cancelled');
  assert.ok(ended.json.progress < 0.5, `cancelled at ${ended.json.progress}`);
  console.log(`vortex march cancelled ${Date.now() - t0} ms after the DELETE, at progress ${ended.json.progress.toFixed(3)}`);
});

test('the vortex model: synchronous HHC refused up front; as jobs, the sensitivity matrix cached by case', async () => {
  // The default march (12 revolutions of 180 steps, ~12 s of CPU each) times the sensitivity's evaluations.
  const heavy = await call('POST', '/v1/sensitivity', {body: {model: {aerodynamics: 'vortex'}, sensitivity: {harmonics: [3]}}});
  assert.equal(heavy.status, 422, heavy.text.slice(0, 300));
  assertContract('POST', '/v1/sensitivity', heavy);
  assert.equal(heavy.json.code, 'too_much_work');
  assert.equal(heavy.json.pointer, '/model/aerodynamics');
  assert.match(heavy.json.detail, /Prefer: respond-async/);
  const opt = await call('POST', '/v1/optimisations', {body: {model: {aerodynamics: 'vortex'}, optimisation: {harmonics: [3]}}});
  assert.equal(opt.status, 422, opt.text.slice(0, 300));
  assert.equal(opt.json.code, 'too_much_work');

  const body = (rpm) => ({...vortexCase({}, rpm), sensitivity: {harmonics: [3], scheme: 'forward'}});
  const job = async (b) => {
    const r = await call('POST', '/v1/sensitivity', {body: b, headers: {Prefer: 'respond-async'}});
    assert.equal(r.status, 202, r.text);
    const d = await waitJob(svc.base, r.json.id);
    assert.equal(d.json.state, 'succeeded', d.text.slice(0, 300));
    return d.json.result;
  };
  const first = await job(body(610));
  const again = await job(body(610));
  const other = await job(body(620));
  // (610 rpm: no other test of this suite asks for this case, so the first one computes it.)
  assert.equal(first.sensitivity.cached, false);
  assert.ok(first.statistics.model_evaluations > 0);
  assert.equal(again.sensitivity.cached, true, 'the same case and options: the matrix from the cache');
  assert.equal(again.statistics.model_evaluations, 0, 'no model evaluation for a cached matrix');
  assert.equal(again.sensitivity.key, first.sensitivity.key);
  assert.deepEqual(again.matrix, first.matrix);
  assert.equal(other.sensitivity.cached, false, 'another case is computed');
  assert.notEqual(other.sensitivity.key, first.sensitivity.key);
  assert.ok(other.statistics.model_evaluations > 0);
  // A single-step optimisation of the same case shares the entry (its exact matrix falls back to forward, 1 deg).
  const r = await call('POST', '/v1/optimisations', {body: {...vortexCase({}, 610), optimisation: {harmonics: [3]}},
                                                     headers: {Prefer: 'respond-async'}});
  assert.equal(r.status, 202, r.text);
  const d = await waitJob(svc.base, r.json.id);
  assert.equal(d.json.state, 'succeeded', d.text.slice(0, 300));
  assert.equal(d.json.result.sensitivity.cached, true);
  assert.match(d.json.result.message, /finite|forward/);
});

test('the vortex model: a sensitivity refused synchronously runs as a job, and then synchronously from the cache', async () => {
  // 120 steps x 6 revolutions: about 1.3 s of CPU an evaluation by the estimate, 4 evaluations, past a 3 s deadline.
  const own = await startService({args: ['--request-deadline-s', '3']});
  try {
    const body = {operating_point: {rpm: 600, pitch: {amplitude_deg: 20}}, sensitivity: {harmonics: [3]},
                  model: {aerodynamics: 'vortex', vortex: {steps_per_revolution: 120, min_revolutions: 6, max_revolutions: 6, average_revolutions: 2}}};
    const refused = await request(own.base, 'POST', '/v1/sensitivity', {body});
    assert.equal(refused.status, 422, refused.text.slice(0, 300));
    assert.equal(refused.json.code, 'too_much_work');
    const j = await request(own.base, 'POST', '/v1/sensitivity', {body, headers: {Prefer: 'respond-async'}});
    assert.equal(j.status, 202, j.text);
    const done = await waitJob(own.base, j.json.id, {timeoutMs: 240000});
    assert.equal(done.json.state, 'succeeded', done.text.slice(0, 300));
    assert.equal(done.json.result.sensitivity.cached, false);
    const cached = await request(own.base, 'POST', '/v1/sensitivity', {body});
    assert.equal(cached.status, 200, cached.text.slice(0, 300));
    assertContract('POST', '/v1/sensitivity', cached);
    assert.equal(cached.json.sensitivity.cached, true);
    assert.equal(cached.json.statistics.model_evaluations, 0);
    assert.deepEqual(cached.json.matrix, done.json.result.matrix);
  } finally { await own.stop(); }
});

test('GET /metrics: Prometheus text with requests, latency, evaluations, jobs', async () => {
  const r = await call('GET', '/metrics');
  assert.equal(r.status, 200);
  assertContract('GET', '/metrics', r);
  for (const re of [/^cyclo_http_requests_total\{route="\/v1\/performance",method="POST",status="200"\} \d+$/m,
                    /^cyclo_http_request_duration_seconds_bucket\{route="\/v1\/performance",le="\+Inf"\} \d+$/m,
                    /^cyclo_model_evaluations_total\{operation="performance"\} [1-9]\d*$/m,
                    /^cyclo_jobs\{state="succeeded"\} [1-9]\d*$/m,
                    /^cyclo_jobs\{state="cancelled"\} [1-9]\d*$/m,
                    /^cyclo_cams_stored [1-9]\d*$/m,
                    new RegExp(`^cyclo_store_info\\{backend="${STORE}"\\} 1$`, 'm')]) {
    assert.match(r.text, re);
  }
});

test('the access log is one JSON object per request', () => {
  const entries = svc.lines.map((l) => JSON.parse(l)).filter((j) => j.method);
  assert.ok(entries.length > 10);
  for (const e of entries) {
    for (const k of ['time', 'method', 'path', 'status', 'bytes', 'duration_ms', 'request_id']) assert.ok(k in e, k);
  }
});

// Every request example in the contract is one the service takes: what a reader copies from api/openapi.yaml
// works as it stands (a stored name gets a suffix so that the example's name is free on this shared service).
test('every request example in api/openapi.yaml is accepted as it stands', async () => {
  const {contract} = await import('./lib/harness.mjs');
  const example = (p, m) => contract.paths[p][m].requestBody.content['application/json'].example;
  const accept = async (m, p, url, body) => {
    const r = await call(m.toUpperCase(), url, {body});
    assert.ok([200, 201, 202].includes(r.status), `${m.toUpperCase()} ${p}: the contract's example got ${r.status} ${r.text.slice(0, 400)}`);
    assertContract(m.toUpperCase(), p, r);
    if (r.status === 202) {
      const done = await waitJob(svc.base, r.json.id, {timeoutMs: 300000});
      assert.equal(done.json.state, 'succeeded', `${p}: the example's job ${JSON.stringify(done.json.error)}`);
    }
    return r;
  };
  const unique = (body) => ('name' in body ? {...body, name: `${body.name}-${Date.now().toString(36)}`} : body);
  let cam, campaign;
  for (const [p, ops] of Object.entries(contract.paths)) {
    if (p.includes('{')) continue;
    for (const [m, op] of Object.entries(ops)) {
      const body = op?.requestBody?.content?.['application/json']?.example;
      if (body === undefined) continue;
      const r = await accept(m, p, p, p === '/v1/calibrations' || p === '/v1/aerofoils' ? unique(body) : body);
      if (p === '/v1/cams') cam = r.json;
      if (p === '/v1/campaigns') campaign = r.json;
    }
  }
  assert.ok(cam && campaign, 'the contract has examples for POST /v1/cams and POST /v1/campaigns');
  await accept('patch', '/v1/cams/{id}', `/v1/cams/${cam.id}`, example('/v1/cams/{id}', 'patch'));
  await accept('put', '/v1/campaigns/{id}/controller', `/v1/campaigns/${campaign.id}/controller`,
               example('/v1/campaigns/{id}/controller', 'put'));
  await accept('post', '/v1/campaigns/{id}/perturbation-cams', `/v1/campaigns/${campaign.id}/perturbation-cams`,
               example('/v1/campaigns/{id}/perturbation-cams', 'post'));
  await accept('post', '/v1/campaigns/{id}/confirmation-cams', `/v1/campaigns/${campaign.id}/confirmation-cams`,
               example('/v1/campaigns/{id}/confirmation-cams', 'post'));
});
