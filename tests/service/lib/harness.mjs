// Shared test harness: starts cyclo-service on a free loopback port, validates responses against
// api/openapi.yaml with ajv (OpenAPI 3.1 schemas are JSON Schema 2020-12), and cleans up.
import {execFileSync, spawn} from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import assert from 'node:assert/strict';
import Ajv2020 from 'ajv/dist/2020.js';
import addFormats from 'ajv-formats';
import YAML from 'yaml';

export const SOURCE = process.env.CYCLO_SOURCE || path.resolve(import.meta.dirname, '../../..');
export const BIN = process.env.CYCLO_BIN || path.join(SOURCE, 'build/bin');
export const SERVICE = path.join(BIN, 'cyclo-service');

export function tempDir(prefix = 'cyclo-svc-') {
  return fs.mkdtempSync(path.join(os.tmpdir(), prefix));
}

// The store the services under test use: 'sqlite' (the default, in the data directory) or, with
// CYCLO_TEST_STORE=postgresql, a database of its own per data directory on the tests' PostgreSQL cluster
// (tests/pg: the file CYCLO_TEST_PG_URI_FILE names holds its URI), so that a restart on the same data directory
// finds the same store, as it would with SQLite.
export const STORE = process.env.CYCLO_TEST_STORE || 'sqlite';

/// The --database for a data directory: none for SQLite; for PostgreSQL the URI of the directory's database,
/// created on first use and remembered in the directory.
export function databaseFor(dataDir) {
  if (STORE !== 'postgresql') return null;
  const marker = path.join(dataDir, '.pg-database');
  if (fs.existsSync(marker)) return fs.readFileSync(marker, 'utf8').trim();
  const cluster = fs.readFileSync(process.env.CYCLO_TEST_PG_URI_FILE, 'utf8').trim();
  const name = 'svc_' + path.basename(dataDir).toLowerCase().replace(/[^a-z0-9]/g, '_');
  execFileSync('psql', [cluster, '-qAtc', `CREATE DATABASE "${name}"`], {stdio: ['ignore', 'ignore', 'inherit']});
  const uri = cluster.slice(0, cluster.lastIndexOf('/') + 1) + name;
  fs.writeFileSync(marker, uri + '\n');
  return uri;
}

/// Starts the service with --port 0 and waits for its "listening" log line (at most 20 s).
export async function startService({dataDir = tempDir(), args = [], env = {}} = {}) {
  const database = args.includes('--database') ? null : databaseFor(dataDir);
  if (database) args = ['--database', database, ...args];
  const proc = spawn(SERVICE, ['--bind', '127.0.0.1', '--port', '0', '--data-dir', dataDir, ...args], {
    env: {...process.env, ...env},
    stdio: ['ignore', 'ignore', 'pipe'],
  });
  const lines = [];
  let buffered = '';
  const port = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('service did not start: ' + lines.join('\n'))), 20000);
    proc.stderr.on('data', (chunk) => {
      buffered += chunk.toString();
      let i;
      while ((i = buffered.indexOf('\n')) >= 0) {
        const line = buffered.slice(0, i);
        buffered = buffered.slice(i + 1);
        lines.push(line);
        try {
          const j = JSON.parse(line);
          if (j.message === 'listening') { clearTimeout(timer); resolve(j.port); }
        } catch { /* not JSON: a startup error */ }
      }
    });
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error('service exited ' + code + ': ' + lines.join('\n'))); });
  });
  proc.removeAllListeners('exit');
  const exited = new Promise((resolve) => proc.on('exit', (code, signal) => resolve({code, signal})));
  const base = `http://127.0.0.1:${port}`;
  return {
    proc, port, base, dataDir, lines, exited,
    async stop(signal = 'SIGTERM') {
      if (proc.exitCode !== null || proc.signalCode !== null) return exited;
      proc.kill(signal);
      const t = setTimeout(() => proc.kill('SIGKILL'), 15000);
      const r = await exited;
      clearTimeout(t);
      return r;
    },
  };
}

/// fetch with a JSON body (`body` an object, or `raw` text sent as application/json unless `headers` give a
/// Content-Type); returns {status, headers, text, json, bytes}.
export async function request(base, method, url, {body, raw, headers = {}, token} = {}) {
  const h = {...headers};
  if (token) h.Authorization = 'Bearer ' + token;
  let payload;
  const typed = Object.keys(h).some((k) => k.toLowerCase() === 'content-type');
  if (raw !== undefined) { payload = raw; if (!typed) h['Content-Type'] = 'application/json'; }  // raw JSON text
  else if (body !== undefined) { payload = JSON.stringify(body); if (!typed) h['Content-Type'] = 'application/json'; }
  const res = await fetch(base + url, {method, headers: h, body: payload, signal: AbortSignal.timeout(120000)});
  const bytes = Buffer.from(await res.arrayBuffer());
  const text = bytes.toString('utf8');
  let json;
  const ct = res.headers.get('content-type') || '';
  if (ct.includes('json')) json = JSON.parse(text);
  return {status: res.status, headers: res.headers, text, json, bytes};
}

// ---------- the contract ----------

export const contract = YAML.parse(fs.readFileSync(path.join(SOURCE, 'api/openapi.yaml'), 'utf8'));
const ajv = new Ajv2020({strict: false, allErrors: true});
addFormats(ajv);
ajv.addFormat('binary', true);
ajv.addSchema({...contract, $id: 'openapi'});
const compiled = new Map();

const esc = (s) => s.replace(/~/g, '~0').replace(/\//g, '~1');

function resolve(node, ptr) {
  while (node && node.$ref) {
    ptr = node.$ref.slice(1);
    node = ptr.split('/').slice(1).reduce((o, k) => o[k.replace(/~1/g, '/').replace(/~0/g, '~')], contract);
  }
  return {node, ptr};
}

/// Asserts `res` is what the contract says `method pathTemplate` answers with its status:
/// the status is documented, the Content-Type matches, and a JSON body validates against the schema.
export function assertContract(method, pathTemplate, res) {
  const op = contract.paths[pathTemplate]?.[method.toLowerCase()];
  assert.ok(op, `no operation ${method} ${pathTemplate} in the contract`);
  const entry = op.responses[String(res.status)];
  assert.ok(entry, `${method} ${pathTemplate}: status ${res.status} is not documented (body ${res.text.slice(0, 300)})`);
  const {node, ptr} = resolve(entry, `/paths/${esc(pathTemplate)}/${method.toLowerCase()}/responses/${res.status}`);
  if (!node.content) return;
  const ct = (res.headers.get('content-type') || '').split(';')[0].trim();
  assert.ok(node.content[ct], `${method} ${pathTemplate} ${res.status}: content type ${ct} not in ${Object.keys(node.content)}`);
  if (!ct.includes('json')) return;
  const key = `openapi#${ptr}/content/${esc(ct)}/schema`;
  if (!compiled.has(key)) compiled.set(key, ajv.compile({$ref: key}));
  const validate = compiled.get(key);
  if (!validate(res.json)) {
    assert.fail(`${method} ${pathTemplate} ${res.status} body does not match the contract: ` +
      JSON.stringify(validate.errors.slice(0, 5), null, 1) + '\nbody: ' + res.text.slice(0, 500));
  }
}

/// Polls a job until it leaves queued/running (bounded).
export async function waitJob(base, id, {timeoutMs = 120000, token} = {}) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    const r = await request(base, 'GET', '/v1/jobs/' + id, {token});
    assertContract('GET', '/v1/jobs/{id}', r);
    if (!['queued', 'running'].includes(r.json.state)) return r;
    if (Date.now() > end) throw new Error('job ' + id + ' still ' + r.json.state);
    await new Promise((ok) => setTimeout(ok, 100));
  }
}

export const smallCam = {
  operating_point: {rpm: 600, pitch: {amplitude_deg: 40}},
  hhc: [{harmonic: 3, amplitude_deg: 2, phase_deg: 10}],
  cam: {bearing_od_mm: 10},
};

/// The entries of a zip archive (a 3MF package) by name, inflated: read from its central directory, so a
/// package that is not a well-formed zip fails here.
export function readZip(buf) {
  let eocd = -1;
  for (let i = buf.length - 22; i >= Math.max(0, buf.length - 22 - 65535); --i) {
    if (buf.readUInt32LE(i) === 0x06054b50) { eocd = i; break; }
  }
  assert.ok(eocd >= 0, 'a zip: no end of central directory record');
  let count = buf.readUInt16LE(eocd + 10);
  let p = buf.readUInt32LE(eocd + 16);
  if (p === 0xffffffff || count === 0xffff) {  // Zip64: the locator just before points at the Zip64 end record
    assert.equal(buf.readUInt32LE(eocd - 20), 0x07064b50, 'a Zip64 end of central directory locator');
    const z = Number(buf.readBigUInt64LE(eocd - 12));
    assert.equal(buf.readUInt32LE(z), 0x06064b50, 'a Zip64 end of central directory record');
    count = Number(buf.readBigUInt64LE(z + 32));
    p = Number(buf.readBigUInt64LE(z + 48));
  }
  const entries = new Map();
  for (let k = 0; k < count; ++k) {
    assert.equal(buf.readUInt32LE(p), 0x02014b50, 'a central directory entry');
    const method = buf.readUInt16LE(p + 10);
    let csize = buf.readUInt32LE(p + 20), size = buf.readUInt32LE(p + 24);
    const nameLen = buf.readUInt16LE(p + 28), extraLen = buf.readUInt16LE(p + 30), commentLen = buf.readUInt16LE(p + 32);
    let local = buf.readUInt32LE(p + 42);
    const name = buf.subarray(p + 46, p + 46 + nameLen).toString('utf8');
    // Zip64 (libzip writes it): the fields that read 0xFFFFFFFF are in the extra field 0x0001, in this order.
    for (let e = p + 46 + nameLen; e + 4 <= p + 46 + nameLen + extraLen;) {
      const tag = buf.readUInt16LE(e), len = buf.readUInt16LE(e + 2);
      if (tag === 0x0001) {
        let q = e + 4;
        const next = () => { const v = Number(buf.readBigUInt64LE(q)); q += 8; return v; };
        if (size === 0xffffffff) size = next();
        if (csize === 0xffffffff) csize = next();
        if (local === 0xffffffff) local = next();
      }
      e += 4 + len;
    }
    assert.equal(buf.readUInt32LE(local), 0x04034b50, `a local header for ${name}`);
    const data = local + 30 + buf.readUInt16LE(local + 26) + buf.readUInt16LE(local + 28);
    const raw = buf.subarray(data, data + csize);
    assert.ok(method === 0 || method === 8, `${name}: stored or deflated (method ${method})`);
    const bytes = method === 8 ? zlib.inflateRawSync(raw) : raw;
    assert.equal(bytes.length, size, `${name}: its stated size`);
    entries.set(name, bytes);
    p += 46 + nameLen + extraLen + commentLen;
  }
  return entries;
}

// ---------- raw HTTP, for what fetch cannot send (bytes outside ASCII in the path, slow clients) ----------

/// Writes `data` (a string taken byte for byte, or a Buffer) on a new connection and reads the answer until
/// the server closes it or `timeoutMs` passes. Resolves {status, headers, body, json, ms}; status is 0 when
/// the connection closed without an answer, and `timedOut` is true when nothing complete arrived in time.
/// `headers.get(name)` and `text` as with request(), so assertContract takes the result.
export function rawHttp(port, data, {timeoutMs = 10000} = {}) {
  return new Promise((resolve) => {
    const started = Date.now();
    const sock = net.connect(port, '127.0.0.1');
    const chunks = [];
    let done = false;
    const finish = (timedOut) => {
      if (done) return;
      done = true;
      clearTimeout(timer);
      sock.destroy();
      const p = parseHttp(Buffer.concat(chunks));
      const headers = {get: (k) => p.headers[k.toLowerCase()] ?? null, raw: p.headers};
      resolve({...p, headers, text: p.body, timedOut, ms: Date.now() - started});
    };
    const timer = setTimeout(() => finish(true), timeoutMs);
    sock.on('connect', () => sock.write(typeof data === 'string' ? Buffer.from(data, 'latin1') : data));
    sock.on('data', (c) => {
      chunks.push(c);
      const p = parseHttp(Buffer.concat(chunks));
      if (p.complete) finish(false);
    });
    sock.on('error', () => finish(false));
    sock.on('close', () => finish(false));
  });
}

function parseHttp(buf) {
  const end = buf.indexOf('\r\n\r\n');
  if (end < 0) return {status: 0, headers: {}, body: '', complete: false};
  const head = buf.subarray(0, end).toString('latin1').split('\r\n');
  const status = Number(head[0].split(' ')[1]) || 0;
  const headers = {};
  for (const line of head.slice(1)) {
    const i = line.indexOf(':');
    if (i > 0) headers[line.slice(0, i).trim().toLowerCase()] = line.slice(i + 1).trim();
  }
  const bodyBytes = buf.subarray(end + 4);
  const length = headers['content-length'] !== undefined ? Number(headers['content-length']) : undefined;
  const complete = length !== undefined && bodyBytes.length >= length;
  const body = bodyBytes.subarray(0, length ?? bodyBytes.length).toString('utf8');
  let json;
  if ((headers['content-type'] || '').includes('json') && complete) {
    try { json = JSON.parse(body); } catch { /* left undefined */ }
  }
  return {status, headers, body, json, complete};
}

/// A connection that sends a request head one line at a time, `intervalMs` apart, and never finishes
/// (a slow client). Returns {socket, closed: Promise<{ms, data}>}: when and with what the server ended it.
export function slowClient(port, {intervalMs = 10000, path = '/healthz'} = {}) {
  const sock = net.connect(port, '127.0.0.1');
  const started = Date.now();
  let data = '';
  let timer;
  sock.on('connect', () => {
    sock.write(`GET ${path} HTTP/1.1\r\n`);
    timer = setInterval(() => { if (!sock.destroyed) sock.write(`X-Slow-${Date.now()}: 1\r\n`); }, intervalMs);
  });
  sock.on('data', (c) => { data += c.toString('latin1'); });
  sock.on('error', () => {});
  const closed = new Promise((resolve) => sock.on('close', () => { clearInterval(timer); resolve({ms: Date.now() - started, data}); }));
  return {socket: sock, closed, stop() { clearInterval(timer); sock.destroy(); }};
}

/// CPU time (user + system) of a process in seconds, from /proc (Linux).
export function cpuSeconds(pid) {
  const stat = fs.readFileSync(`/proc/${pid}/stat`, 'utf8');
  const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
  return (Number(fields[11]) + Number(fields[12])) / 100;  // utime, stime in clock ticks (USER_HZ = 100)
}

/// Resident memory of a process in MB, from /proc (Linux).
export function rssMB(pid) {
  const m = /VmRSS:\s+(\d+) kB/.exec(fs.readFileSync(`/proc/${pid}/status`, 'utf8'));
  return m ? Number(m[1]) / 1024 : NaN;
}

export const sleep = (ms) => new Promise((ok) => setTimeout(ok, ms));
