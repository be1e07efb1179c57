// Access control: off by default; with a tokens file writes need a write token (401/403), reads need
// a token unless --open-reads.
import {test} from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {startService, request, assertContract, tempDir} from './lib/harness.mjs';

const WRITE = 'w-0123456789abcdef0123';
const READ = 'r-0123456789abcdef0123';
const perf = {operating_point: {rpm: 600}};

function tokensFile() {
  const dir = tempDir();
  const f = path.join(dir, 'tokens');
  fs.writeFileSync(f, `# test tokens\n${WRITE} write\n\n${READ} read\n`);
  return f;
}

test('auth off: everything open', async () => {
  const svc = await startService();
  try {
    assert.equal((await request(svc.base, 'POST', '/v1/performance', {body: perf})).status, 200);
    assert.equal((await request(svc.base, 'GET', '/v1/cams')).status, 200);
  } finally { await svc.stop(); }
});

test('auth on, reads closed', async () => {
  const svc = await startService({args: ['--tokens-file', tokensFile()]});
  try {
    const none = await request(svc.base, 'POST', '/v1/performance', {body: perf});
    assert.equal(none.status, 401);
    assert.equal(none.json.code, 'unauthorized');
    assertContract('POST', '/v1/performance', none);
    const bad = await request(svc.base, 'POST', '/v1/performance', {body: perf, token: 'x'.repeat(20)});
    assert.equal(bad.status, 401);
    const ro = await request(svc.base, 'POST', '/v1/performance', {body: perf, token: READ});
    assert.equal(ro.status, 403);
    assert.equal(ro.json.code, 'forbidden');
    assertContract('POST', '/v1/performance', ro);
    assert.equal((await request(svc.base, 'POST', '/v1/performance', {body: perf, token: WRITE})).status, 200);
    assert.equal((await request(svc.base, 'POST', '/v1/cams', {body: {}, token: READ})).status, 403);

    const list = await request(svc.base, 'GET', '/v1/cams');
    assert.equal(list.status, 401);
    assertContract('GET', '/v1/cams', list);
    assert.equal((await request(svc.base, 'GET', '/v1/cams', {token: READ})).status, 200);
    assert.equal((await request(svc.base, 'GET', '/v1/cams', {token: WRITE})).status, 200);
    assert.equal((await request(svc.base, 'GET', '/metrics')).status, 401);
    for (const open of ['/healthz', '/openapi.yaml', '/', '/app.js']) {
      assert.equal((await request(svc.base, 'GET', open)).status, 200, open);
    }
  } finally { await svc.stop(); }
});

test('auth on, --open-reads (also from CYCLO_OPEN_READS)', async () => {
  for (const opts of [{args: ['--tokens-file', tokensFile(), '--open-reads']},
                      {env: {CYCLO_TOKENS_FILE: tokensFile(), CYCLO_OPEN_READS: 'true'}}]) {
    const svc = await startService(opts);
    try {
      assert.equal((await request(svc.base, 'GET', '/v1/cams')).status, 200);
      assert.equal((await request(svc.base, 'GET', '/metrics')).status, 200);
      assert.equal((await request(svc.base, 'POST', '/v1/performance', {body: perf})).status, 401);
      assert.equal((await request(svc.base, 'DELETE', '/v1/jobs/01ARZ3NDEKTSV4RRFFQ69G5FAV', {token: READ})).status, 403);
      // A cam's label is edited with the write scope, as it is deleted.
      assert.equal((await request(svc.base, 'PATCH', '/v1/cams/01ARZ3NDEKTSV4RRFFQ69G5FAV', {body: {label: 'x'}})).status, 401);
      assert.equal((await request(svc.base, 'PATCH', '/v1/cams/01ARZ3NDEKTSV4RRFFQ69G5FAV', {body: {label: 'x'}, token: READ})).status, 403);
    } finally { await svc.stop(); }
  }
});

test('a malformed tokens file stops the service at start with the line number', async () => {
  const dir = tempDir();
  const f = path.join(dir, 'tokens');
  fs.writeFileSync(f, `${WRITE} admin\n`);
  await assert.rejects(startService({args: ['--tokens-file', f]}), /tokens:1: scope must be 'read' or 'write'/);
});
