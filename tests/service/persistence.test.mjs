// Persistence: cams and jobs survive a restart; SIGKILL in the middle of cam requests leaves the store
// consistent (every listed cam whole); jobs a killed process left running come back failed/interrupted (SQLite).
// ctest runs it twice: on SQLite, and as service.pg.persistence with every service on PostgreSQL.
import {test} from 'node:test';
import assert from 'node:assert/strict';
import {spawnSync} from 'node:child_process';
import {startService, request, assertContract, tempDir, smallCam, waitJob, STORE, SERVICE, databaseFor} from './lib/harness.mjs';

test('a cam survives a graceful restart (SIGTERM)', async () => {
  const dataDir = tempDir();
  let svc = await startService({dataDir});
  const c = await request(svc.base, 'POST', '/v1/cams', {body: smallCam});
  assert.equal(c.status, 201, c.text);
  const stl = await request(svc.base, 'GET', `/v1/cams/${c.json.id}/cam.stl`);
  const r = await svc.stop('SIGTERM');
  assert.equal(r.code, 0, 'clean exit on SIGTERM');
  assert.ok(svc.lines.some((l) => l.includes('"stopped"')));

  svc = await startService({dataDir});
  try {
    const g = await request(svc.base, 'GET', '/v1/cams/' + c.json.id);
    assert.equal(g.status, 200);
    assertContract('GET', '/v1/cams/{id}', g);
    const stl2 = await request(svc.base, 'GET', `/v1/cams/${c.json.id}/cam.stl`);
    assert.ok(stl2.bytes.equals(stl.bytes), 'the same STL bytes after the restart');
  } finally {
    await svc.stop();
  }
});

// Issue 11: a cam's label and an edit of its notes are on disk when acknowledged, and stay after a restart.
test('a cam\'s label and edited notes survive a restart', async () => {
  const dataDir = tempDir();
  let svc = await startService({dataDir});
  const c = await request(svc.base, 'POST', '/v1/cams', {body: {...smallCam, label: 'rig A', notes: 'first'}});
  assert.equal(c.status, 201, c.text);
  const p = await request(svc.base, 'PATCH', '/v1/cams/' + c.json.id, {body: {notes: 'reprinted\n0.1 mm shim'}});
  assert.equal(p.status, 200, p.text);
  await svc.stop('SIGTERM');
  svc = await startService({dataDir});
  try {
    const g = await request(svc.base, 'GET', '/v1/cams/' + c.json.id);
    assertContract('GET', '/v1/cams/{id}', g);
    assert.equal(g.json.label, 'rig A');
    assert.equal(g.json.notes, 'reprinted\n0.1 mm shim');
  } finally {
    await svc.stop();
  }
});

test('SIGTERM lets an in-flight cam request finish and be stored', async () => {
  const dataDir = tempDir();
  let svc = await startService({dataDir});
  const pending = request(svc.base, 'POST', '/v1/cams', {body: smallCam});
  await new Promise((ok) => setTimeout(ok, 150));
  svc.proc.kill('SIGTERM');
  const res = await pending;
  await svc.exited;
  assert.equal(res.status, 201, 'the in-flight request was answered');
  svc = await startService({dataDir});
  try {
    const g = await request(svc.base, 'GET', '/v1/cams/' + res.json.id);
    assert.equal(g.status, 200, 'what was acknowledged is stored');
  } finally {
    await svc.stop();
  }
});

test('SIGKILL during cam requests: after restart every acknowledged cam is whole, no half cam exists', async () => {
  const dataDir = tempDir();
  let svc = await startService({dataDir, args: ['--threads', '2']});
  const acknowledged = [];
  const inflight = [];
  for (let i = 0; i < 6; ++i) {
    inflight.push(request(svc.base, 'POST', '/v1/cams', {body: smallCam})
      .then((r) => { if (r.status === 201) acknowledged.push(r.json.id); })
      .catch(() => {}));
    await new Promise((ok) => setTimeout(ok, 120));
  }
  await new Promise((ok) => setTimeout(ok, 300));
  svc.proc.kill('SIGKILL');
  await Promise.all(inflight);
  await svc.exited;

  svc = await startService({dataDir});
  try {
    const list = await request(svc.base, 'GET', '/v1/cams?limit=100');
    assertContract('GET', '/v1/cams', list);
    const stored = list.json.items.map((c) => c.id);
    for (const id of acknowledged) assert.ok(stored.includes(id), 'acknowledged cam ' + id + ' survived SIGKILL');
    for (const id of stored) {
      for (const f of ['cam.stl', 'cam.dxf', 'preview.svg', 'departure.svg']) {
        const r = await request(svc.base, 'GET', `/v1/cams/${id}/${f}`);
        assert.equal(r.status, 200);
        assert.ok(r.bytes.length > 0, `${id}/${f} is not empty`);
      }
      const stl = await request(svc.base, 'GET', `/v1/cams/${id}/cam.stl`);
      assert.equal(stl.bytes.length, 84 + 50 * stl.bytes.readUInt32LE(80));
    }
    const h = await request(svc.base, 'GET', '/healthz');
    assert.equal(h.status, 200);
  } finally {
    await svc.stop();
  }
});

// SQLite only: its one process owns the file, so a restart marks what it left running. A PostgreSQL store is
// shared by replicas and leaves the jobs of a process that died to the job queue's leases (store.h).
test('a sweep running when the process is killed comes back failed with code interrupted',
     {skip: STORE === 'postgresql' && 'a PostgreSQL store leaves other processes\' jobs to the queue\'s leases'}, async () => {
  const dataDir = tempDir();
  let svc = await startService({dataDir});
  const big = {sweep: {harmonics: [3, 4, 5, 6], amplitudes_deg: {min: 0, max: 6, count: 30}, phase_count: 72}};
  const j = await request(svc.base, 'POST', '/v1/sweeps', {body: big});
  assert.equal(j.status, 202);
  const small = {sweep: {harmonics: [3], amplitudes_deg: {min: 0, max: 2, count: 3}, phase_count: 4}};
  const done = await request(svc.base, 'POST', '/v1/sweeps', {body: small});  // queued behind it
  await new Promise((ok) => setTimeout(ok, 300));
  svc.proc.kill('SIGKILL');
  await svc.exited;

  svc = await startService({dataDir});
  try {
    for (const id of [j.json.id, done.json.id]) {
      const r = await waitJob(svc.base, id);
      assert.equal(r.json.state, 'failed');
      assert.equal(r.json.error.code, 'interrupted');
    }
    assert.ok(svc.lines.some((l) => l.includes('interrupted')), 'the restart says so in the log');
  } finally {
    await svc.stop();
  }
});

test('SIGTERM with a sweep running: the process stops promptly and records the job as interrupted', async () => {
  const dataDir = tempDir();
  let svc = await startService({dataDir});
  const big = {sweep: {harmonics: [3, 4, 5, 6], amplitudes_deg: {min: 0, max: 6, count: 30}, phase_count: 72}};
  const j = await request(svc.base, 'POST', '/v1/sweeps', {body: big});
  assert.equal(j.status, 202);
  await new Promise((ok) => setTimeout(ok, 300));
  const t0 = Date.now();
  const r = await svc.stop('SIGTERM');
  assert.equal(r.code, 0);
  assert.ok(Date.now() - t0 < 10000, 'the running sweep was cancelled, not awaited');
  svc = await startService({dataDir});
  try {
    const g = await request(svc.base, 'GET', '/v1/jobs/' + j.json.id);
    assertContract('GET', '/v1/jobs/{id}', g);
    if (STORE === 'postgresql') {
      // The shared queue: the stopping replica gave its chunks back; the job goes on (here, or on any replica).
      assert.ok(['queued', 'running'].includes(g.json.state), g.text);
      assert.equal(g.json.error, undefined);
      assert.equal((await request(svc.base, 'DELETE', '/v1/jobs/' + j.json.id)).status, 202);
      return;
    }
    assert.equal(g.json.state, 'failed');
    assert.equal(g.json.error.code, 'interrupted');
  } finally {
    await svc.stop();
  }
});

// --database: a bad value stops the service at start with the reason, and a password given in it is printed
// nowhere (the refusal, the log, /healthz, /metrics).
test('--database: a bad value is refused at start; the password is never printed', async () => {
  const secret = 'n0t-f0r-l0gs';
  for (const bad of [`mysql://cyclo:${secret}@db/cyclo`, `postgresql://cyclo:${secret}@db/cyclo?sslmod=off`, 'sqlite:']) {
    const r = spawnSync(SERVICE, ['--database', bad, '--port', '0'], {encoding: 'utf8', timeout: 20000});
    assert.equal(r.status, 2, r.stderr);
    assert.match(r.stderr, /--database/);
    assert.ok(!r.stderr.includes(secret), r.stderr);
  }
  if (STORE !== 'postgresql') return;
  // The tests' cluster trusts loopback, so a password in the URI is accepted and ignored: a running service
  // holds one, and must not show it.
  const dataDir = tempDir();
  const uri = databaseFor(dataDir).replace('postgres@', `postgres:${secret}@`);
  const svc = await startService({dataDir, args: ['--database', uri]});
  try {
    const h = await request(svc.base, 'GET', '/healthz');
    assert.equal(h.json.store, 'postgresql');
    const m = await request(svc.base, 'GET', '/metrics');
    assert.ok(!m.text.includes(secret) && !h.text.includes(secret));
    const listening = svc.lines.map((l) => JSON.parse(l)).find((l) => l.message === 'listening');
    assert.equal(listening.store, 'postgresql');
    assert.ok(listening.database.includes('postgres:***@'), listening.database);
  } finally {
    await svc.stop();
  }
  assert.ok(!svc.lines.join('\n').includes(secret), 'no log line holds the password');
});

// Two services started at once on one empty PostgreSQL database (two replicas): one migrates, the other waits
// for it; both answer with the one schema, and a cam stored through one is listed and downloaded through the
// other, byte for byte.
test('two services on one PostgreSQL database: one schema, a cam stored by one is served by the other',
     {skip: STORE !== 'postgresql' && 'PostgreSQL only'}, async () => {
  const dataA = tempDir(), dataB = tempDir();
  const uri = databaseFor(dataA);
  const [a, b] = await Promise.all([startService({dataDir: dataA, args: ['--database', uri]}),
                                    startService({dataDir: dataB, args: ['--database', uri]})]);
  try {
    for (const svc of [a, b]) {
      const h = await request(svc.base, 'GET', '/healthz');
      assert.equal(h.status, 200);
      assert.equal(h.json.schema_version, 11);
      assert.equal(h.json.store, 'postgresql');
    }
    const c = await request(a.base, 'POST', '/v1/cams', {body: smallCam});
    assert.equal(c.status, 201, c.text);
    const listed = await request(b.base, 'GET', '/v1/cams?limit=5');
    assert.ok(listed.json.items.some((i) => i.id === c.json.id), 'listed by the other service');
    for (const file of ['cam.stl', 'cam.3mf', 'cam.dxf']) {
      const one = await request(a.base, 'GET', `/v1/cams/${c.json.id}/${file}`);
      const other = await request(b.base, 'GET', `/v1/cams/${c.json.id}/${file}`);
      assert.equal(other.status, 200, file);
      assert.ok(other.bytes.length > 0 && other.bytes.equals(one.bytes), `${file}: the same bytes through both`);
    }
    const deleted = await request(b.base, 'DELETE', `/v1/cams/${c.json.id}`);
    assert.equal(deleted.status, 204);
    assert.equal((await request(a.base, 'GET', `/v1/cams/${c.json.id}`)).status, 404);
  } finally {
    await Promise.all([a.stop(), b.stop()]);
  }
});
