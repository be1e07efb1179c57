// Two cyclo-service replicas on one PostgreSQL database (the tests' cluster, tests/pg): the store and the job
// queue they share (README "Scaling"). Run with CYCLO_TEST_STORE=postgresql (ctest service.pg.replicas); the
// oracle for the sweeps is the same sweep run whole by one process on SQLite.
import {test} from 'node:test';
import assert from 'node:assert/strict';
import {execFileSync} from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import {startService, request, assertContract, tempDir, smallCam, waitJob, STORE, databaseFor} from './lib/harness.mjs';

const skip = STORE !== 'postgresql' && 'needs the PostgreSQL cluster (CYCLO_TEST_STORE=postgresql)';

// 2 harmonics x 20 amplitudes x 50 phases = 2,000 points, 40 chunks; at 3600 steps per revolution a point is a
// few milliseconds, so the sweep lasts long enough for both replicas to take chunks and to be killed mid-way.
const SWEEP = {model: {steps_per_revolution: 3600},
               sweep: {harmonics: [3, 4], amplitudes_deg: {min: 0, max: 4, count: 20}, phase_count: 50}};
const POINTS = 2000, CHUNKS = 40;
// Short leases so that a killed replica's chunks are claimed again within seconds (default 30 s).
const LEASE = ['--lease-s', '2'];

/// The database's answer to one query (psql, unaligned), for what the HTTP API does not show (the chunks).
function sql(uri, query) {
  return execFileSync('psql', [uri, '-qAtc', query], {encoding: 'utf8'}).trim();
}

/// A replica on the directory's database (each replica its own data directory, one database).
function replica(dataDir, id, extra = []) {
  return startService({dataDir: tempDir(), args: ['--database', databaseFor(dataDir), '--replica-id', id,
                                                  '--sweep-threads', '1', ...LEASE, ...extra]});
}

let oracle;
/// The sweep run whole by one process on SQLite (computed once).
async function singleProcessSweep() {
  if (oracle) return oracle;
  const dir = tempDir();
  const svc = await startService({dataDir: dir, args: ['--database', 'sqlite:' + path.join(dir, 'cyclo.db')]});
  try {
    const h = await request(svc.base, 'GET', '/healthz');
    assert.equal(h.json.store, 'sqlite');
    const j = await request(svc.base, 'POST', '/v1/sweeps', {body: SWEEP});
    assert.equal(j.status, 202, j.text);
    const done = await waitJob(svc.base, j.json.id, {timeoutMs: 600000});
    assert.equal(done.json.state, 'succeeded', done.text);
    oracle = done.json.result;
    return oracle;
  } finally {
    await svc.stop();
  }
}

/// Every point of a finished sweep job once: the chunks all done, each once, the shares adding up to the grid.
function assertEveryPointOnce(uri, job) {
  assert.equal(job.state, 'succeeded', JSON.stringify(job).slice(0, 500));
  assert.equal(job.result.statistics.points_done, POINTS);
  for (const h of job.result.harmonics) for (const row of h.j) for (const v of row) assert.equal(typeof v, 'number');
  assert.equal(sql(uri, `SELECT count(*), count(DISTINCT idx), sum(points) FROM job_chunks WHERE job_id = '${job.id}' AND state = 'done'`),
               `${CHUNKS}|${CHUNKS}|${POINTS}`);
  assert.equal(job.replicas.reduce((n, r) => n + r.chunks, 0), CHUNKS);
  assert.equal(job.replicas.reduce((n, r) => n + r.points, 0), POINTS);
}

/// Waits until the job has `chunks` chunks done (read from the database).
async function chunksDone(uri, id, chunks) {
  for (let i = 0; i < 1200; ++i) {
    if (Number(sql(uri, `SELECT count(*) FROM job_chunks WHERE job_id = '${id}' AND state = 'done'`)) >= chunks) return;
    await new Promise((ok) => setTimeout(ok, 100));
  }
  throw new Error('job ' + id + ' did not get to ' + chunks + ' chunks');
}

test('two replicas: a cam written through one is listed and downloaded byte-identical through the other', {skip}, async () => {
  const dir = tempDir();
  const a = await replica(dir, 'a'), b = await replica(dir, 'b');
  try {
    const c = await request(a.base, 'POST', '/v1/cams', {body: smallCam});
    assert.equal(c.status, 201, c.text);
    const list = await request(b.base, 'GET', '/v1/cams');
    assertContract('GET', '/v1/cams', list);
    assert.ok(list.json.items.some((x) => x.id === c.json.id), list.text.slice(0, 300));
    for (const f of ['cam.stl', 'cam.3mf', 'cam.dxf', 'preview.svg']) {
      const fromA = await request(a.base, 'GET', `/v1/cams/${c.json.id}/${f}`);
      const fromB = await request(b.base, 'GET', `/v1/cams/${c.json.id}/${f}`);
      assert.equal(fromA.status, 200, f);
      assert.equal(fromB.status, 200, f);
      assert.ok(fromA.bytes.length > 0, f);
      assert.ok(fromB.bytes.equals(fromA.bytes), f + ' differs between the replicas');
    }
  } finally {
    await Promise.all([a.stop(), b.stop()]);
  }
});

test('two replicas: a 2,000-point sweep submitted to one is worked by both and equals the single-process sweep', {skip}, async () => {
  const reference = await singleProcessSweep();
  const dir = tempDir();
  const uri = databaseFor(dir);
  const a = await replica(dir, 'a'), b = await replica(dir, 'b');
  try {
    const j = await request(a.base, 'POST', '/v1/sweeps', {body: SWEEP});
    assert.equal(j.status, 202, j.text);
    // Progress and the job from the other replica while it runs.
    await chunksDone(uri, j.json.id, 1);
    const mid = await request(b.base, 'GET', '/v1/jobs/' + j.json.id);
    assertContract('GET', '/v1/jobs/{id}', mid);
    assert.ok(mid.json.progress > 0, mid.text);
    const done = await waitJob(b.base, j.json.id, {timeoutMs: 600000});
    assertEveryPointOnce(uri, done.json);
    const shares = Object.fromEntries(done.json.replicas.map((r) => [r.replica, r]));
    assert.deepEqual(Object.keys(shares).sort(), ['a', 'b'], JSON.stringify(done.json.replicas));
    assert.ok(shares.a.points > 0 && shares.b.points > 0, JSON.stringify(done.json.replicas));
    // Point for point: every J, V, reduction, grid coordinate and best point as one process computes them.
    assert.deepEqual(done.json.result.harmonics, reference.harmonics);
    assert.deepEqual(done.json.result.baseline, reference.baseline);
    console.log('shares', JSON.stringify(done.json.replicas));
  } finally {
    await Promise.all([a.stop(), b.stop()]);
  }
});

test('two replicas: SIGKILL of one mid-sweep, the other finishes it with every point once', {skip}, async () => {
  const reference = await singleProcessSweep();
  const dir = tempDir();
  const uri = databaseFor(dir);
  const a = await replica(dir, 'a'), b = await replica(dir, 'b');
  try {
    const j = await request(a.base, 'POST', '/v1/sweeps', {body: SWEEP});
    assert.equal(j.status, 202, j.text);
    // Wait until b holds a chunk, then kill it there.
    let held = '';
    for (let i = 0; i < 1200 && !held; ++i) {
      held = sql(uri, `SELECT string_agg(idx::text, ',') FROM job_chunks WHERE job_id = '${j.json.id}' AND lease_owner = 'b' AND state = 'running'`);
      if (!held) await new Promise((ok) => setTimeout(ok, 50));
    }
    assert.ok(held, 'replica b never claimed a chunk');
    b.proc.kill('SIGKILL');
    await b.exited;
    const done = await waitJob(a.base, j.json.id, {timeoutMs: 600000});
    assertEveryPointOnce(uri, done.json);
    assert.deepEqual(done.json.result.harmonics, reference.harmonics);
    // The chunk b died holding was claimed again (a second attempt) and finished by a.
    for (const idx of held.split(',')) {
      const [attempts, by] = sql(uri, `SELECT attempts, done_by FROM job_chunks WHERE job_id = '${j.json.id}' AND idx = ${idx}`).split('|');
      assert.ok(Number(attempts) >= 2, `chunk ${idx}: attempts ${attempts}`);
      assert.equal(by, 'a', `chunk ${idx}`);
    }
  } finally {
    await Promise.all([a.stop(), b.stop()]);
  }
});

test('two replicas: SIGKILL of both mid-sweep and a restart resume and complete it', {skip}, async () => {
  const reference = await singleProcessSweep();
  const dir = tempDir();
  const uri = databaseFor(dir);
  const a = await replica(dir, 'a'), b = await replica(dir, 'b');
  let a2, b2;
  try {
    const j = await request(a.base, 'POST', '/v1/sweeps', {body: SWEEP});
    assert.equal(j.status, 202, j.text);
    await chunksDone(uri, j.json.id, 4);
    a.proc.kill('SIGKILL');
    b.proc.kill('SIGKILL');
    await Promise.all([a.exited, b.exited]);
    const before = Number(sql(uri, `SELECT count(*) FROM job_chunks WHERE job_id = '${j.json.id}' AND state = 'done'`));
    assert.ok(before < CHUNKS, 'the sweep was over before the kill');
    a2 = await replica(dir, 'a2');
    b2 = await replica(dir, 'b2');
    const restarted = await request(b2.base, 'GET', '/v1/jobs/' + j.json.id);
    assert.ok(['queued', 'running'].includes(restarted.json.state), restarted.text);  // not interrupted
    const done = await waitJob(a2.base, j.json.id, {timeoutMs: 600000});
    assertEveryPointOnce(uri, done.json);
    assert.deepEqual(done.json.result.harmonics, reference.harmonics);
    // The chunks finished before the kill are kept (by a and b), the rest done after the restart.
    const by = Object.fromEntries(done.json.replicas.map((r) => [r.replica, r.chunks]));
    assert.equal((by.a || 0) + (by.b || 0), before, JSON.stringify(done.json.replicas));
    assert.ok((by.a2 || 0) + (by.b2 || 0) > 0, JSON.stringify(done.json.replicas));
  } finally {
    await Promise.all([a.stop(), b.stop(), a2?.stop(), b2?.stop()]);
  }
});

test('two replicas started at once on an empty database: one schema, no error', {skip}, async () => {
  const dir = tempDir();
  const uri = databaseFor(dir);
  assert.equal(sql(uri, "SELECT count(*) FROM information_schema.tables WHERE table_schema = 'public'"), '0');
  const [a, b] = await Promise.all([replica(dir, 'a'), replica(dir, 'b')]);
  try {
    for (const svc of [a, b]) {
      const h = await request(svc.base, 'GET', '/healthz');
      assert.equal(h.status, 200);
      assert.equal(h.json.schema_version, 11);
      assert.equal(h.json.store, 'postgresql');
      assert.ok(!svc.lines.some((l) => /"level":"error"/.test(l)), svc.lines.join('\n'));
    }
    assert.equal(sql(uri, 'SELECT count(*), min(version), max(version) FROM schema_version'), '1|11|11');
    assert.equal(sql(uri, "SELECT count(*) FROM information_schema.tables WHERE table_name = 'job_chunks'"), '1');
    // Both serve the same store and queue: a job submitted to one is read and cancelled through the other.
    const j = await request(a.base, 'POST', '/v1/sweeps', {body: SWEEP});
    const x = await request(b.base, 'DELETE', '/v1/jobs/' + j.json.id);
    assert.equal(x.status, 202, x.text);
    assert.equal(x.json.state, 'cancelled');
    assert.equal((await request(a.base, 'GET', '/v1/jobs/' + j.json.id)).json.state, 'cancelled');
  } finally {
    await Promise.all([a.stop(), b.stop()]);
  }
});
