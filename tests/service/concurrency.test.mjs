// Many simultaneous requests of mixed kinds, all answered correctly; and a saturated pool answers
// 503 with Retry-After at once instead of queueing without bound.
import {test} from 'node:test';
import assert from 'node:assert/strict';
import {startService, request, requestOnce, assertContract, smallCam, waitJob} from './lib/harness.mjs';

test('60 simultaneous mixed requests all answered correctly', async () => {
  // All 60 come from one address: the per-address connection cap (16 by default) is raised for them.
  const svc = await startService({args: ['--threads', '2', '--max-queue', '64', '--max-connections-per-address', '64']});
  try {
    const kinds = [
      ['POST', '/v1/performance', '/v1/performance', {body: {operating_point: {rpm: 500 + Math.random() * 200}}}, 200],
      ['POST', '/v1/performance', '/v1/performance', {body: {operating_point: {rpm: -1}}}, 422],
      ['POST', '/v1/optimisations', '/v1/optimisations', {body: {optimisation: {harmonics: [3]}}}, 200],
      ['POST', '/v1/cams', '/v1/cams', {body: smallCam}, 201],
      ['GET', '/v1/cams?limit=5', '/v1/cams', {}, 200],
      ['GET', '/healthz', '/healthz', {}, 200],
      ['POST', '/v1/sweeps', '/v1/sweeps', {body: {sweep: {harmonics: [3], amplitudes_deg: {min: 0, max: 2, count: 2}, phase_count: 3}}}, 202],
      ['POST', '/v1/performance', '/v1/performance', {raw: '{'}, 400],
    ];
    const work = [];
    for (let i = 0; i < 60; ++i) {
      const [m, u, tpl, o, status] = kinds[i % kinds.length];
      // Each on a connection of its own (requestOnce says why: fetch's pool meets the service reclaiming idle
      // keep-alive connections under load).
      work.push(requestOnce(svc.base, m, u, o).then((r) => ({r, m, tpl, status})));
    }
    const results = await Promise.all(work);
    for (const {r, m, tpl, status} of results) {
      assert.equal(r.status, status, `${m} ${tpl}: ${r.text.slice(0, 200)}`);
      assertContract(m, tpl, r);
    }
    const perf = results.filter((x) => x.tpl === '/v1/performance' && x.status === 200);
    for (const {r} of perf) assert.ok(r.json.mean.thrust_n > 0);
    for (const {r} of results.filter((x) => x.status === 202)) {
      assert.equal((await waitJob(svc.base, r.json.id)).json.state, 'succeeded');
    }
    const ids = new Set(results.filter((x) => x.status === 201).map((x) => x.r.json.id));
    assert.equal(ids.size, results.filter((x) => x.status === 201).length, 'distinct cam ids');
  } finally {
    await svc.stop();
  }
});

test('saturated: --threads 1 --max-queue 1 turns the excess away with 503 overloaded and Retry-After', async () => {
  const svc = await startService({args: ['--threads', '1', '--max-queue', '1']});
  try {
    const slow = {operating_point: {rpm: 600}, model: {steps_per_revolution: 3600, harmonics: 64}};
    const results = await Promise.all(Array.from({length: 8}, () => requestOnce(svc.base, 'POST', '/v1/cams', {body: smallCam})));
    const statuses = results.map((r) => r.status);
    assert.ok(statuses.filter((s) => s === 201).length >= 2, statuses.join(','));
    const rejected = results.filter((r) => r.status === 503);
    assert.ok(rejected.length >= 1, 'some were turned away: ' + statuses.join(','));
    for (const r of rejected) {
      assert.equal(r.json.code, 'overloaded');
      assert.equal(r.headers.get('retry-after'), '1');
      assertContract('POST', '/v1/cams', r);
    }
    const ok = await request(svc.base, 'POST', '/v1/performance', {body: slow});
    assert.equal(ok.status, 200, 'served again once the burst is over');
  } finally {
    await svc.stop();
  }
});
