// What can be checked of the container without a Docker engine: the image builds with the Makefile's
// own commands and dependency script, and its entrypoint and compose file use only flags and
// environment variables that cyclo-service accepts.
import {test} from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {execFileSync, spawnSync} from 'node:child_process';
import YAML from 'yaml';
import {SOURCE, SERVICE} from './lib/harness.mjs';

const dockerfile = fs.readFileSync(path.join(SOURCE, 'docker/Dockerfile'), 'utf8');
const makefile = fs.readFileSync(path.join(SOURCE, 'Makefile'), 'utf8');
const compose = YAML.parse(fs.readFileSync(path.join(SOURCE, 'docker/compose.yaml'), 'utf8'));
const help = execFileSync(SERVICE, ['--help'], {encoding: 'utf8'});

// Dockerfile instructions with continuation lines joined.
const instructions = dockerfile.replace(/\\\n/g, ' ').split('\n').map((l) => l.trim()).filter((l) => l && !l.startsWith('#'));

function recipe(target) {
  const lines = makefile.split('\n');
  const start = lines.findIndex((l) => l.startsWith(target + ':'));
  assert.ok(start >= 0, 'Makefile target ' + target);
  const out = [];
  for (let i = start + 1; i < lines.length && lines[i].startsWith('\t'); ++i) out.push(lines[i].slice(1).trim());
  return out;
}

test('multi-stage Debian 12 image, non-root, data volume, health check', () => {
  const froms = instructions.filter((l) => l.startsWith('FROM '));
  assert.ok(froms.length >= 2, 'multi-stage');
  for (const f of froms) assert.match(f, /^FROM debian:12\b/);
  assert.ok(instructions.some((l) => /^USER (?!root)\S+/.test(l)), 'non-root USER');
  assert.ok(instructions.includes('VOLUME /data'));
  assert.ok(instructions.some((l) => l.startsWith('HEALTHCHECK') && l.includes('/healthz')));
});

test('the build stage runs the Makefile\'s dependency script and build commands', () => {
  const runs = instructions.filter((l) => l.startsWith('RUN ')).map((l) => l.slice(4));
  const deps = recipe('deps');
  assert.deepEqual(deps, ['docker/install-deps.sh']);
  assert.ok(runs.some((r) => r.split('&&')[0].trim() === 'docker/install-deps.sh'), 'install-deps.sh in the build stage');
  assert.ok(runs.some((r) => r.includes('install-deps.sh runtime')), 'install-deps.sh runtime in the runtime stage');
  const build = recipe('build').map((c) => c.replace(/\$\(BUILD_DIR\)/g, 'build').replace(/\$\(JOBS\)/g, '$(nproc)'));
  assert.ok(build.length >= 2);
  for (const cmd of build) assert.ok(runs.includes(cmd), `Dockerfile runs "${cmd}" exactly as the Makefile does`);
  const ci = fs.readFileSync(path.join(SOURCE, '.ci/run'), 'utf8');
  assert.match(ci, /^make test$/m, 'CI runs make test, whose build is the same recipe');
  assert.ok(recipe('test')[0].includes('ctest'));
});

test('the entrypoint and compose command use flags cyclo-service accepts', () => {
  const ep = instructions.find((l) => l.startsWith('ENTRYPOINT '));
  const argv = JSON.parse(ep.slice('ENTRYPOINT '.length));
  assert.equal(path.basename(argv[0]), 'cyclo-service');
  const copied = instructions.find((l) => l.startsWith('COPY --from=build'));
  assert.ok(copied.includes('build/bin/cyclo-service'), 'the image holds the binary the build produced');
  const flags = [...argv.slice(1), ...(compose.services.cyclo.command || [])];
  for (const f of flags.filter((a) => a.startsWith('--'))) {
    assert.ok(help.includes('  ' + f.split('=')[0] + ' '), `${f} is in cyclo-service --help`);
  }
  // The binary parses exactly these arguments (values checked too); --help makes it exit at once.
  const r = spawnSync(SERVICE, [...flags, '--help'], {encoding: 'utf8'});
  assert.equal(r.status, 0, r.stderr);
  for (const name of Object.keys(compose.services.cyclo.environment || {})) {
    assert.ok(help.includes('env ' + name + '\n'), `${name} is documented in --help`);
  }
  assert.deepEqual(compose.services.cyclo.volumes, ['cyclo-data:/data']);
  assert.equal(compose.services.cyclo.build.dockerfile, 'docker/Dockerfile');
});

test('.dockerignore keeps host build trees and node_modules out of the context', () => {
  const ignore = fs.readFileSync(path.join(SOURCE, '.dockerignore'), 'utf8').split('\n').map((l) => l.trim());
  for (const p of ['build', 'build-*', '**/node_modules', 'data']) assert.ok(ignore.includes(p), p);
});

test('the Makefile runs the service', () => {
  const run = recipe('run');
  assert.ok(run.some((l) => l.includes('$(BUILD_DIR)/bin/cyclo-service') && l.includes('--data-dir ./data')));
});
