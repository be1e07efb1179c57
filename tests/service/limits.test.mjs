// One request must never starve the service (issue 10, findings 3, 4, 5 and the memory part of 8): slow
// clients, the per-address connection cap and the reserved /healthz path; the compute deadline, the
// evaluation budget, the job path for long work and cancellation when the client goes away; reads that
// never run the model; cam output limits, the store quota and DELETE /v1/cams/{id}; resident memory under
// mixed load.
//
// Thresholds here are the acceptance criteria (/healthz within a second while every worker is held,
// the CPU freed within a second of a disconnect), measured on the loopback interface.
import {test} from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';
import {startService, request, requestOnce, rawHttp, slowClient, cpuSeconds, rssMB, sleep, assertContract, waitJob, tempDir,
        smallCam} from './lib/harness.mjs';

// The expensive request: a global optimiser on eight harmonics at the finest allowed grid.
const HEAVY = {optimisation: {method: 'nlopt', nlopt_algorithm: 'GN_ISRES', harmonics: [3, 5, 6, 7, 9, 10, 11, 13],
                              max_evaluations: 2000},
               model: {steps_per_revolution: 3600, inflow_tolerance: 1e-12}};

async function timed(base, method, url, opts = {}) {
  const t0 = Date.now();
  const r = await Promise.race([request(base, method, url, opts),
                                sleep(5000).then(() => ({status: 0, text: 'no answer within 5 s'}))]);
  return {...r, ms: Date.now() - t0};
}

test('finding 3: 24 slow clients hold every worker; /healthz still answers within a second, the rest 503 at once', async () => {
  // threads 2 + max-queue 16 + 4 = 22 connection workers; the per-address cap is lifted so one address can hold all.
  const svc = await startService({args: ['--threads', '2', '--max-queue', '16', '--max-connections-per-address', '100']});
  const slow = Array.from({length: 24}, () => slowClient(svc.port, {intervalMs: 1000}));
  try {
    await sleep(1500);
    const worst = {healthz: 0, other: 0};
    for (let i = 0; i < 5; ++i) {
      const h = await timed(svc.base, 'GET', '/healthz');
      assert.equal(h.status, 200, h.text);
      assertContract('GET', '/healthz', h);
      worst.healthz = Math.max(worst.healthz, h.ms);
      const p = await timed(svc.base, 'POST', '/v1/performance', {body: {}});
      assert.equal(p.status, 503, p.text);
      assert.equal(p.json.code, 'overloaded');
      assert.ok(Number(p.headers.get('retry-after')) >= 1);
      assertContract('POST', '/v1/performance', p);
      worst.other = Math.max(worst.other, p.ms);
    }
    console.log(`24 slow clients: worst /healthz ${worst.healthz} ms, worst 503 ${worst.other} ms`);
    assert.ok(worst.healthz < 1000, `/healthz took ${worst.healthz} ms`);
    assert.ok(worst.other < 1000, `the 503 took ${worst.other} ms`);
  } finally {
    for (const s of slow) s.stop();
  }
  // Once the slow clients are gone the service serves again.
  await sleep(300);
  const ok = await timed(svc.base, 'POST', '/v1/performance', {body: {}});
  assert.equal(ok.status, 200, ok.text);
  await svc.stop();
});

test('finding 3: a head that trickles in is cut at the header timeout (408); connections past the per-address cap get 503', async () => {
  const svc = await startService({args: ['--header-timeout-s', '2', '--max-connections-per-address', '4']});
  try {
    const trickle = slowClient(svc.port, {intervalMs: 300});
    const end = await trickle.closed;
    assert.match(end.data, /^HTTP\/1\.1 408 /, end.data.slice(0, 100));
    assert.match(end.data, /"code":"request_timeout"/);
    assert.ok(end.ms >= 1800 && end.ms < 4000, `closed after ${end.ms} ms`);

    const held = Array.from({length: 4}, () => slowClient(svc.port, {intervalMs: 300}));
    await sleep(300);
    const r = await rawHttp(svc.port, 'GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n', {timeoutMs: 3000});
    assert.equal(r.status, 503, r.body);
    assert.equal(r.json.code, 'too_many_connections');
    assert.ok(r.ms < 1000, `the refusal took ${r.ms} ms`);
    assertContract('GET', '/healthz', r);
    for (const h of held) h.stop();
    await sleep(300);
    assert.equal((await request(svc.base, 'GET', '/healthz')).status, 200);
  } finally { await svc.stop(); }
});

test('finding 3: idle keep-alive connections give their workers up to new connections', async () => {
  // threads 1 + max-queue 1 + 4 = 6 workers, each held by a keep-alive connection idle after one request.
  const svc = await startService({args: ['--threads', '1', '--max-queue', '1']});
  const idle = [];
  try {
    for (let i = 0; i < 6; ++i) {
      const sock = net.connect(svc.port, '127.0.0.1');
      sock.on('error', () => {});
      await new Promise((ok) => sock.on('connect', ok));
      const answered = new Promise((ok) => sock.once('data', ok));
      sock.write('GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n');
      await answered;
      idle.push(sock);
    }
    for (let i = 0; i < 3; ++i) {
      const r = await timed(svc.base, 'POST', '/v1/performance', {body: {}});
      assert.equal(r.status, 200, r.text.slice(0, 200));
      assert.ok(r.ms < 1000, `served after ${r.ms} ms`);
    }
  } finally {
    for (const s of idle) s.destroy();
    await svc.stop();
  }
});

test('finding 4: past the deadline a synchronous optimisation is 422 too_much_work; as a job it runs', async () => {
  const svc = await startService({args: ['--request-deadline-s', '2', '--job-deadline-s', '3', '--request-max-evaluations', '500']});
  try {
    const t0 = Date.now();
    const r = await request(svc.base, 'POST', '/v1/optimisations', {body: HEAVY});
    const ms = Date.now() - t0;
    assert.equal(r.status, 422, r.text.slice(0, 300));
    assert.equal(r.json.code, 'too_much_work');
    assert.match(r.json.detail, /Prefer: respond-async/);
    assertContract('POST', '/v1/optimisations', r);
    // Up front: more evaluations than a synchronous request may run is refused before any work.
    assert.equal(r.json.pointer, '/optimisation/max_evaluations', 'the evaluation budget is checked first');
    const heavy = {...HEAVY, optimisation: {...HEAVY.optimisation, max_evaluations: 400}};
    const t1 = Date.now();
    const d = await request(svc.base, 'POST', '/v1/optimisations', {body: heavy});
    const dms = Date.now() - t1;
    assert.equal(d.status, 422, d.text.slice(0, 300));
    assert.equal(d.json.code, 'too_much_work');
    assert.match(d.json.detail, /2 s/);
    assert.ok(dms < 4000, `stopped after ${dms} ms`);
    console.log(`deadline 2 s: refused up front in ${ms} ms, stopped at the deadline after ${dms} ms`);

    // As a job: accepted, and bounded by the job deadline. The job runs the full 2000 evaluations (five times the
    // 400 that already outran 2 s above), so it cannot finish inside 3 s on any machine this test runs on.
    const a = await request(svc.base, 'POST', '/v1/optimisations', {body: HEAVY, headers: {Prefer: 'respond-async'}});
    assert.equal(a.status, 202, a.text.slice(0, 300));
    assert.equal(a.json.kind, 'optimisation');
    assert.equal(a.headers.get('preference-applied'), 'respond-async');
    assertContract('POST', '/v1/optimisations', a);
    const done = await waitJob(svc.base, a.json.id, {timeoutMs: 20000});
    assert.equal(done.json.state, 'failed');
    assert.equal(done.json.error.code, 'too_much_work');

    // A cheap one as a job succeeds with the synchronous document as its result.
    for (const [url, body] of [['/v1/optimisations', {optimisation: {harmonics: [3]}}], ['/v1/sensitivity', {sensitivity: {harmonics: [3]}}]]) {
      const j = await request(svc.base, 'POST', url, {body, headers: {Prefer: 'respond-async'}});
      assert.equal(j.status, 202, j.text);
      const ok = await waitJob(svc.base, j.json.id);
      assert.equal(ok.json.state, 'succeeded', JSON.stringify(ok.json.error));
      const sync = await request(svc.base, 'POST', url, {body});
      assert.deepEqual(Object.keys(ok.json.result).sort(), Object.keys(sync.json).sort());
    }
  } finally { await svc.stop(); }
});

test('finding 4: an expensive request stops computing within a second of its client going away', async () => {
  const svc = await startService({args: ['--threads', '2']});
  try {
    const body = JSON.stringify(HEAVY);
    const sock = net.connect(svc.port, '127.0.0.1');
    await new Promise((ok) => sock.on('connect', ok));
    sock.on('error', () => {});
    sock.write(`POST /v1/optimisations HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: ${Buffer.byteLength(body)}\r\n\r\n${body}`);
    await sleep(1500);
    const c0 = cpuSeconds(svc.proc.pid);
    await sleep(1000);
    const busy = cpuSeconds(svc.proc.pid) - c0;
    sock.destroy();
    // One core computing; on a machine shared with other work it gets less than a whole one.
    assert.ok(busy > 0.2, `the request should be computing (${busy.toFixed(2)} CPU s in 1 s)`);
    await sleep(1000);
    const c1 = cpuSeconds(svc.proc.pid);
    await sleep(1000);
    const after = cpuSeconds(svc.proc.pid) - c1;
    console.log(`CPU: ${busy.toFixed(2)} s per s while computing, ${after.toFixed(2)} s per s from 1 s after the disconnect`);
    assert.ok(after < 0.15, `still computing after the client left (${after.toFixed(2)} CPU s in 1 s)`);
    await sleep(200);
    const line = svc.lines.map((l) => JSON.parse(l)).find((l) => l.route === '/v1/optimisations' && l.status === 499);
    assert.ok(line, 'the abandoned request is logged with status 499');
  } finally { await svc.stop(); }
});

test('finding 4: reading a campaign never runs the model (the prediction is stored with each run)', async () => {
  const svc = await startService();
  try {
    const evaluations = async () => {
      const m = await request(svc.base, 'GET', '/metrics');
      const line = m.text.split('\n').find((l) => l.startsWith('cyclo_model_evaluations_total{operation="performance"}'));
      return line ? Number(line.split(' ').pop()) : 0;
    };
    const c = await request(svc.base, 'POST', '/v1/campaigns', {body: {name: 'reads', case: {model: {steps_per_revolution: 360}}}});
    assert.equal(c.status, 201, c.text);
    const base = await request(svc.base, 'POST', '/v1/performance', {body: {model: {steps_per_revolution: 360}}});
    const z = base.json.vibration.z;
    const posted = [];
    for (const [kind, hhc] of [['baseline', []], ['perturbation', [{harmonic: 3, sine_deg: 1}]], ['perturbation', [{harmonic: 3, cosine_deg: 1}]]]) {
      const r = await request(svc.base, 'POST', `/v1/campaigns/${c.json.id}/runs`, {body: {kind, hhc, vibration: {z}}});
      assert.equal(r.status, 201, r.text);
      posted.push(r.json);
    }
    const n0 = await evaluations();
    for (let i = 0; i < 3; ++i) {
      const g = await request(svc.base, 'GET', `/v1/campaigns/${c.json.id}`);
      assert.equal(g.status, 200);
      assertContract('GET', '/v1/campaigns/{id}', g);
      assert.deepEqual(g.json.runs.map((r) => r.model), posted.map((r) => r.model), 'the stored prediction');
      const one = await request(svc.base, 'GET', `/v1/campaigns/${c.json.id}/runs/${posted[1].id}`);
      assert.deepEqual(one.json.model, posted[1].model);
    }
    assert.equal(await evaluations(), n0, 'no model evaluation on a read');
  } finally { await svc.stop(); }
});

test('finding 5: cam output limits, the store quota (507) and DELETE /v1/cams/{id}', async () => {
  const svc = await startService({args: ['--store-quota-bytes', String(3 << 20)]});
  try {
    // The disk filler: a draft at the finest chord tolerance on a 5 m plate. Refused before it is cut.
    const huge = {...smallCam, cam: {...smallCam.cam, draft: true, chord_tolerance_mm: 0.0001, outer_diameter_mm: 5000}};
    const t0 = Date.now();
    const big = await request(svc.base, 'POST', '/v1/cams', {body: huge});
    assert.equal(big.status, 422, big.text.slice(0, 300));
    assert.equal(big.json.code, 'output_too_large');
    assert.equal(big.json.pointer, '/cam/chord_tolerance_mm');
    assert.ok(Date.now() - t0 < 3000, `refused after ${Date.now() - t0} ms`);
    assertContract('POST', '/v1/cams', big);
    assert.equal((await request(svc.base, 'POST', '/v1/cam-previews', {body: huge})).status, 422);

    // Fill the quota with ordinary cams: 201s, then 507 store_full, nothing half stored.
    const ids = [];
    let full;
    for (let i = 0; i < 60 && !full; ++i) {
      const r = await request(svc.base, 'POST', '/v1/cams', {body: smallCam});
      if (r.status === 201) ids.push(r.json.id);
      else full = r;
    }
    assert.ok(full, 'the quota was reached');
    assert.equal(full.status, 507, full.text);
    assert.equal(full.json.code, 'store_full');
    assertContract('POST', '/v1/cams', full);
    assert.ok(ids.length >= 1);
    const list = await request(svc.base, 'GET', '/v1/cams?limit=100');
    assert.equal(list.json.items.length, ids.length, 'every acknowledged cam, and no other');

    // DELETE frees room: the next cam is stored.
    const del = await request(svc.base, 'DELETE', '/v1/cams/' + ids[0]);
    assert.equal(del.status, 204, del.text);
    assertContract('DELETE', '/v1/cams/{id}', del);
    assert.equal((await request(svc.base, 'GET', '/v1/cams/' + ids[0])).status, 404);
    assert.equal((await request(svc.base, 'GET', `/v1/cams/${ids[0]}/cam.stl`)).status, 404);
    const again = await request(svc.base, 'DELETE', '/v1/cams/' + ids[0]);
    assert.equal(again.status, 404);
    assertContract('DELETE', '/v1/cams/{id}', again);
    const after = await request(svc.base, 'POST', '/v1/cams', {body: smallCam});
    assert.equal(after.status, 201, after.text);

    // A cam a campaign run names is kept (409 cam_in_use) until the run is removed.
    const c = await request(svc.base, 'POST', '/v1/campaigns', {body: {name: 'uses a cam', case: {model: {steps_per_revolution: 360}}}});
    const perf = await request(svc.base, 'POST', '/v1/performance', {body: {model: {steps_per_revolution: 360}}});
    const run = await request(svc.base, 'POST', `/v1/campaigns/${c.json.id}/runs`,
                              {body: {kind: 'baseline', hhc: [], cam_id: after.json.id, vibration: {z: perf.json.vibration.z}}});
    assert.equal(run.status, 201, run.text);
    const inUse = await request(svc.base, 'DELETE', '/v1/cams/' + after.json.id);
    assert.equal(inUse.status, 409);
    assert.equal(inUse.json.code, 'cam_in_use');
    assertContract('DELETE', '/v1/cams/{id}', inUse);
    assert.equal((await request(svc.base, 'DELETE', `/v1/campaigns/${c.json.id}/runs/${run.json.id}`)).status, 204);
    assert.equal((await request(svc.base, 'DELETE', '/v1/cams/' + after.json.id)).status, 204);
  } finally { await svc.stop(); }

  // With tokens, deleting needs the write scope.
  const dir = tempDir();
  const tokens = path.join(dir, 'tokens');
  fs.writeFileSync(tokens, 'w-0123456789abcdef0123 write\nr-0123456789abcdef0123 read\n');
  const auth = await startService({args: ['--tokens-file', tokens]});
  try {
    const cam = await request(auth.base, 'POST', '/v1/cams', {body: smallCam, token: 'w-0123456789abcdef0123'});
    assert.equal(cam.status, 201);
    assert.equal((await request(auth.base, 'DELETE', '/v1/cams/' + cam.json.id)).status, 401);
    assert.equal((await request(auth.base, 'DELETE', '/v1/cams/' + cam.json.id, {token: 'r-0123456789abcdef0123'})).status, 403);
    assert.equal((await request(auth.base, 'DELETE', '/v1/cams/' + cam.json.id, {token: 'w-0123456789abcdef0123'})).status, 204);
  } finally { await auth.stop(); }
});

test('finding 8: resident memory under mixed load stays bounded (malloc arenas capped)', async () => {
  const svc = await startService({args: ['--threads', '2', '--max-queue', '64', '--max-connections-per-address', '64']});
  try {
    const rss0 = rssMB(svc.proc.pid);
    const kinds = [
      ['POST', '/v1/performance', {body: {model: {steps_per_revolution: 3600, time_history: true}}}],
      ['POST', '/v1/optimisations', {body: {optimisation: {method: 'ipopt', harmonics: [3, 5]}}}],
      ['POST', '/v1/cam-previews', {body: smallCam}],
      ['POST', '/v1/sensitivity', {body: {sensitivity: {harmonics: [1, 2, 3, 4, 5, 6, 7, 8]}}}],
      ['GET', '/v1/cams?limit=100', {}],
    ];
    let peak = rss0;
    for (let round = 0; round < 6; ++round) {
      const answers = await Promise.all(Array.from({length: 40}, (_, i) => requestOnce(svc.base, kinds[i % kinds.length][0],
                                                                                       kinds[i % kinds.length][1], kinds[i % kinds.length][2])));
      for (const a of answers) assert.ok(a.status === 200 || a.status === 503, `${a.status}: ${a.text.slice(0, 200)}`);
      peak = Math.max(peak, rssMB(svc.proc.pid));
    }
    await sleep(500);
    const settled = rssMB(svc.proc.pid);
    console.log(`RSS: ${rss0.toFixed(1)} MB at start, peak ${peak.toFixed(1)} MB, ${settled.toFixed(1)} MB after 6 x 40 mixed requests`);
    // Before the arena cap and the trim this load left 87 MB resident (issue 10: 450 MB after longer runs).
    assert.ok(settled < 60, `resident memory ${settled.toFixed(1)} MB after the load`);
  } finally { await svc.stop(); }
});
