#!/usr/bin/env python3
"""The deployment files, checked without a container runtime (ctest container.deploy).

    tests/container/deploy_test.py SOURCE_DIR      (CYCLO_BIN: the build's bin/, for cyclo-service --help)

docker/compose.yaml is validated by a compose implementation where one is installed (Debian 12 packages
docker-compose 1.29, which the test set of docker/install-deps.sh installs; docker's compose plugin and
podman-compose are not packaged there), and in any case read with PyYAML and checked against the subset of
the compose specification it uses, written out below (keys, types, durations, references between services,
profiles), and then for what the deployment must be: the default service unchanged, the profile "scaled" with PostgreSQL, two replicas
whose database URI comes from an env file, a balancer, health checks on /healthz and depends_on
service_healthy. The Kubernetes manifests in docker/k8s/ are checked likewise: kinds, replica count, probes on
/healthz, resources, non-root with a read-only root file system, every Secret reference resolving to a key of
the Secret template, placeholders only in that template, and the image name equal to compose's.

Each check returns a list of problems; the tests at the end run them on the repository's files (no problem) and
on altered copies (the problem named), so that a check that never fires would be seen.
"""
import copy
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

import yaml

SOURCE = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), '../..'))
BIN = os.environ.get('CYCLO_BIN', os.path.join(SOURCE, 'build/bin'))


def read(rel):
    with open(os.path.join(SOURCE, rel), encoding='utf-8') as f:
        return f.read()


def load_yaml(rel):
    return yaml.safe_load(read(rel))


def load_all(rel):
    return [d for d in yaml.safe_load_all(read(rel)) if d is not None]


# ---- the compose specification, the part docker/compose.yaml uses ----
TOP_KEYS = {'services', 'volumes', 'networks', 'secrets', 'configs', 'name'}
SERVICE_KEYS = {'build', 'image', 'ports', 'volumes', 'environment', 'env_file', 'command', 'entrypoint',
                'healthcheck', 'depends_on', 'profiles', 'restart', 'stop_signal', 'stop_grace_period',
                'secrets', 'networks', 'deploy', 'user', 'read_only', 'tmpfs'}
BUILD_KEYS = {'context', 'dockerfile', 'args', 'target'}
HEALTH_KEYS = {'test', 'interval', 'timeout', 'retries', 'start_period', 'disable'}
CONDITIONS = {'service_started', 'service_healthy', 'service_completed_successfully'}
RESTART = {'no', 'always', 'on-failure', 'unless-stopped'}
DURATION = re.compile(r'^(\d+(\.\d+)?(us|ms|s|m|h))+$')
PORT = re.compile(r'^((\d{1,3}\.){3}\d{1,3}:)?\d{1,5}:\d{1,5}(/(tcp|udp))?$')
SIGNAL = re.compile(r'^SIG[A-Z0-9]+$')


def compose_schema(c):
    """Structure and types of a compose file, as the specification has them (the keys this project uses)."""
    p = []
    if not isinstance(c, dict):
        return ['the file is not a mapping']
    for k in c:
        if k not in TOP_KEYS and not str(k).startswith('x-'):
            p.append(f'top level: unknown key {k!r}')
    if 'version' in c:
        p.append('top level: "version" is obsolete in the compose specification')
    services = c.get('services')
    if not isinstance(services, dict) or not services:
        return p + ['services: a non-empty mapping expected']
    named_volumes = set((c.get('volumes') or {}).keys())
    for name, s in services.items():
        where = f'services.{name}'
        if not re.fullmatch(r'[a-zA-Z0-9][a-zA-Z0-9_.-]*', name):
            p.append(f'{where}: not a valid service name')
        if not isinstance(s, dict):
            p.append(f'{where}: a mapping expected')
            continue
        for k in s:
            if k not in SERVICE_KEYS and not str(k).startswith('x-'):
                p.append(f'{where}: unknown key {k!r}')
        if 'build' not in s and 'image' not in s:
            p.append(f'{where}: neither build nor image')
        b = s.get('build')
        if b is not None:
            if not isinstance(b, dict) or not set(b) <= BUILD_KEYS or not isinstance(b.get('context'), str):
                p.append(f'{where}.build: a mapping with context (and dockerfile, args, target) expected')
        for k in ('image', 'restart', 'stop_signal', 'stop_grace_period'):
            if k in s and not isinstance(s[k], str):
                p.append(f'{where}.{k}: a string expected, given {s[k]!r}')
        if s.get('restart', 'no') not in RESTART:
            p.append(f'{where}.restart: one of {sorted(RESTART)} expected')
        if isinstance(s.get('stop_signal'), str) and not SIGNAL.match(s['stop_signal']):
            p.append(f'{where}.stop_signal: a signal name expected')
        if isinstance(s.get('stop_grace_period'), str) and not DURATION.match(s['stop_grace_period']):
            p.append(f'{where}.stop_grace_period: a duration expected')
        for port in s.get('ports') or []:
            if not isinstance(port, str) or not PORT.match(port):
                p.append(f'{where}.ports: "[IP:]HOST:CONTAINER" strings expected, given {port!r}')
        env = s.get('environment')
        if env is not None:
            if not isinstance(env, dict):
                p.append(f'{where}.environment: a mapping expected')
            else:
                for k, v in env.items():
                    if not isinstance(v, str):
                        p.append(f'{where}.environment.{k}: a string expected (quote it), given {v!r}')
        ef = s.get('env_file')
        if ef is not None and not (isinstance(ef, str) or (isinstance(ef, list) and all(isinstance(x, str) for x in ef))):
            p.append(f'{where}.env_file: a path or a list of paths expected')
        for k in ('command', 'entrypoint'):
            if k in s and not (isinstance(s[k], str) or (isinstance(s[k], list) and all(isinstance(x, str) for x in s[k]))):
                p.append(f'{where}.{k}: a string or a list of strings expected')
        prof = s.get('profiles')
        if prof is not None and not (isinstance(prof, list) and all(isinstance(x, str) and x for x in prof)):
            p.append(f'{where}.profiles: a list of names expected')
        for v in s.get('volumes') or []:
            if not isinstance(v, str) or ':' not in v:
                p.append(f'{where}.volumes: "SOURCE:TARGET" strings expected, given {v!r}')
                continue
            src = v.split(':')[0]
            if not src.startswith(('.', '/')) and src not in named_volumes:
                p.append(f'{where}.volumes: {src!r} is not a volume declared at the top level')
        h = s.get('healthcheck')
        if h is not None:
            if not isinstance(h, dict) or not set(h) <= HEALTH_KEYS:
                p.append(f'{where}.healthcheck: keys among {sorted(HEALTH_KEYS)} expected')
            else:
                t = h.get('test')
                if not (isinstance(t, str) or (isinstance(t, list) and t and t[0] in ('CMD', 'CMD-SHELL', 'NONE'))):
                    p.append(f'{where}.healthcheck.test: a string or ["CMD" | "CMD-SHELL", ...] expected')
                for k in ('interval', 'timeout', 'start_period'):
                    if k in h and not (isinstance(h[k], str) and DURATION.match(h[k])):
                        p.append(f'{where}.healthcheck.{k}: a duration expected, given {h[k]!r}')
                if 'retries' in h and not (isinstance(h['retries'], int) and h['retries'] > 0):
                    p.append(f'{where}.healthcheck.retries: a positive integer expected')
        d = s.get('depends_on')
        if d is not None:
            deps = d if isinstance(d, dict) else {x: {} for x in d} if isinstance(d, list) else None
            if deps is None:
                p.append(f'{where}.depends_on: a list or a mapping expected')
            else:
                for dep, spec in deps.items():
                    if dep not in services:
                        p.append(f'{where}.depends_on: no service {dep!r}')
                    elif dep == name:
                        p.append(f'{where}.depends_on: itself')
                    if isinstance(d, dict) and (not isinstance(spec, dict) or spec.get('condition') not in CONDITIONS):
                        p.append(f'{where}.depends_on.{dep}.condition: one of {sorted(CONDITIONS)} expected')
                    # A service started with profiles must not need one that only another profile enables.
                    mine, theirs = set(s.get('profiles') or []), set(services.get(dep, {}).get('profiles') or [])
                    if theirs and not (mine and mine <= theirs):
                        p.append(f'{where}.depends_on.{dep}: only in profiles {sorted(theirs)}')
    return p


def env_file(rel):
    """KEY=VALUE lines of an env file (comments and blank lines skipped)."""
    out = {}
    for line in read(rel).splitlines():
        line = line.strip()
        if line and not line.startswith('#'):
            k, _, v = line.partition('=')
            out[k] = v
    return out


URI = re.compile(r'^postgres(ql)?://(?P<user>[^:@/]+):(?P<password>[^@/]*)@(?P<host>[^:/?]+)(:(?P<port>\d+))?/(?P<db>[^?]+)')


def compose_deployment(c, files=None):
    """What the deployment needs of compose.yaml (the file's own structure is compose_schema's)."""
    files = files or {}
    p = []
    services = c['services']
    default = [n for n, s in services.items() if not s.get('profiles')]
    if default != ['cyclo']:
        p.append(f'the services without a profile are {default}, expected the one service cyclo')
    cyclo = services.get('cyclo', {})
    if cyclo.get('volumes') != ['cyclo-data:/data'] or 'env_file' in cyclo or 'CYCLO_DATABASE' in (cyclo.get('environment') or {}):
        p.append('the default service cyclo must keep its SQLite store in the volume cyclo-data and no database URI')
    scaled = {n: s for n, s in services.items() if 'scaled' in (s.get('profiles') or [])}
    replicas = {n: s for n, s in scaled.items() if s.get('image') == cyclo.get('image')}
    if len(replicas) != 2:
        p.append(f'the profile scaled has {len(replicas)} replicas of {cyclo.get("image")}, expected 2')
    pg = [n for n, s in scaled.items() if 'postgres' in (s.get('image') or '')]
    if len(pg) != 1:
        p.append(f'the profile scaled has {len(pg)} PostgreSQL services, expected 1')
        return p
    pg = pg[0]
    others = [n for n in scaled if n not in replicas and n != pg]
    if len(others) != 1:
        p.append(f'the profile scaled has {others} beside PostgreSQL and the replicas, expected one balancer')
        return p
    lb = others[0]
    for n in list(replicas) + [lb]:
        t = (services[n].get('healthcheck') or {}).get('test') or []
        if not any('/healthz' in str(x) for x in t):
            p.append(f'{n}: its health check does not ask /healthz')
    if not services[pg].get('healthcheck'):
        p.append(f'{pg}: no health check (its dependants wait for service_healthy)')
    for n, s in replicas.items():
        env = s.get('environment') or {}
        if 'CYCLO_DATABASE' in env:
            p.append(f'{n}: CYCLO_DATABASE is written inline; it belongs in the env file (it holds the password)')
        dep = (s.get('depends_on') or {}).get(pg, {})
        if dep.get('condition') != 'service_healthy':
            p.append(f'{n}: does not wait for {pg} to be healthy')
        if s.get('ports'):
            p.append(f'{n}: a replica publishes a port; the balancer is the way in')
        if s.get('volumes'):
            p.append(f'{n}: a replica has a volume; in PostgreSQL mode the store is the database')
    for n in replicas:
        if (services[lb].get('depends_on') or {}).get(n, {}).get('condition') != 'service_healthy':
            p.append(f'{lb}: does not wait for {n} to be healthy')
    # The env file: committed as an example with placeholders, the real one ignored by git and the image build.
    files_env = {s.get('env_file') for s in [services[pg], *replicas.values()]}
    if len(files_env) != 1 or None in files_env:
        p.append(f'PostgreSQL and the replicas read {sorted(map(str, files_env))}, expected one env file')
        return p
    (ef,) = files_env
    rel = os.path.normpath(os.path.join('docker', ef))
    example = files.get('example', rel + '.example')
    if not os.path.exists(os.path.join(SOURCE, example)):
        p.append(f'no {example} beside the env file {rel}')
        return p
    if os.path.exists(os.path.join(SOURCE, rel)) and 'keep-local' not in files:
        p.append(f'{rel} exists in the source tree (it holds the password; the example is what is committed)')
    for ignore in ('.gitignore', '.dockerignore'):
        if not any(l.strip().lstrip('/') == rel for l in read(ignore).splitlines()):
            p.append(f'{ignore} does not list {rel}')
    e = env_file(example)
    m = URI.match(e.get('CYCLO_DATABASE', ''))
    if not m:
        p.append(f'{example}: CYCLO_DATABASE is not a postgresql://USER:PASSWORD@HOST[:PORT]/DB URI')
        return p
    pg_env = services[pg].get('environment') or {}
    if m['host'] != pg:
        p.append(f'{example}: the URI names host {m["host"]!r}, the PostgreSQL service is {pg!r}')
    if m['user'] != pg_env.get('POSTGRES_USER') or m['db'] != pg_env.get('POSTGRES_DB'):
        p.append(f'{example}: the URI\'s user and database differ from POSTGRES_USER and POSTGRES_DB of {pg}')
    if m['password'] != e.get('POSTGRES_PASSWORD') or 'CHANGE_ME' not in m['password']:
        p.append(f'{example}: the URI\'s password and POSTGRES_PASSWORD must be the same placeholder CHANGE_ME')
    # The balancer's upstreams are the replicas, on the port the image listens on.
    conf = read(files.get('nginx', 'docker/lb/nginx.conf'))
    upstream = set(re.findall(r'^\s*server\s+([\w.-]+:\d+)', conf, re.M))
    if upstream != {f'{n}:8080' for n in replicas}:
        p.append(f'docker/lb/nginx.conf: upstream servers {sorted(upstream)}, the replicas are {sorted(replicas)} on 8080')
    # Every image is built on the project's Debian 12 base: nothing else is pulled.
    for n, s in services.items():
        b = s.get('build') or {}
        df = os.path.normpath(os.path.join('docker', b.get('context', '.'), b.get('dockerfile', 'Dockerfile')))
        if not os.path.exists(os.path.join(SOURCE, df)):
            p.append(f'{n}: no {df}')
            continue
        for base in re.findall(r'^FROM\s+(\S+)', read(df), re.M):
            if base != 'debian:12':
                p.append(f'{df}: FROM {base}, expected the project\'s debian:12 base')
    return p


# ---- Kubernetes ----
API = {'Deployment': 'apps/v1', 'Service': 'v1', 'Secret': 'v1', 'PodDisruptionBudget': 'policy/v1',
       'Kustomization': 'kustomize.config.k8s.io/v1beta1'}


def quantity(q):
    """A Kubernetes quantity (CPU "500m", "2"; memory "512Mi", "2Gi") as a number."""
    m = re.fullmatch(r'(\d+(\.\d+)?)(m|Ki|Mi|Gi|Ti|k|M|G)?', str(q))
    if not m:
        raise ValueError(q)
    f = {None: 1, 'm': 1e-3, 'k': 1e3, 'M': 1e6, 'G': 1e9, 'Ki': 2**10, 'Mi': 2**20, 'Gi': 2**30, 'Ti': 2**40}[m[3]]
    return float(m[1]) * f


def dockerfile_facts():
    df = read('docker/Dockerfile')
    uid = re.search(r'useradd[^\n]*--uid (\d+)', df)
    ep = re.search(r'^ENTRYPOINT (\[.*\])', df, re.M)
    argv = yaml.safe_load(ep[1]) if ep else []
    port = argv[argv.index('--port') + 1] if '--port' in argv else None
    data = argv[argv.index('--data-dir') + 1] if '--data-dir' in argv else None
    return {'uid': int(uid[1]) if uid else None, 'port': int(port) if port else None, 'data_dir': data}


def k8s_manifests(docs, compose):
    """docs: {file name: [documents]}."""
    p = []
    by_kind = {}
    for f, ds in docs.items():
        for d in ds:
            kind = d.get('kind')
            if kind not in API:
                p.append(f'{f}: kind {kind!r} is not one of {sorted(API)}')
                continue
            if d.get('apiVersion') != API[kind]:
                p.append(f'{f}: {kind} has apiVersion {d.get("apiVersion")!r}, expected {API[kind]}')
            by_kind.setdefault(kind, []).append((f, d))
    for kind in API:
        if len(by_kind.get(kind, [])) != 1:
            p.append(f'{len(by_kind.get(kind, []))} {kind} documents, expected 1')
    if p:
        return p
    (_, dep), (_, svc), (_, sec), (_, pdb), (kf, kus) = (by_kind[k][0] for k in API)
    facts = dockerfile_facts()
    spec = dep.get('spec', {})
    if spec.get('replicas') != 2:
        p.append(f'Deployment: replicas {spec.get("replicas")}, expected 2')
    pod_labels = spec.get('template', {}).get('metadata', {}).get('labels', {})
    sel = spec.get('selector', {}).get('matchLabels', {})
    for what, s in (('Deployment selector', sel), ('Service selector', svc['spec'].get('selector', {})),
                    ('PodDisruptionBudget selector', pdb['spec'].get('selector', {}).get('matchLabels', {}))):
        if not s or any(pod_labels.get(k) != v for k, v in s.items()):
            p.append(f'{what} {s} does not match the pod labels {pod_labels}')
    pod = spec.get('template', {}).get('spec', {})
    containers = pod.get('containers') or []
    if len(containers) != 1:
        return p + [f'Deployment: {len(containers)} containers, expected 1']
    c = containers[0]
    image = compose['services']['cyclo']['image']
    if c.get('image') != image:
        p.append(f'Deployment: image {c.get("image")!r}, compose builds {image!r}')
    ports = {pp.get('name'): pp.get('containerPort') for pp in c.get('ports') or []}
    if ports.get('http') != facts['port']:
        p.append(f'Deployment: container port http is {ports.get("http")}, the image listens on {facts["port"]}')
    tp = svc['spec']['ports'][0].get('targetPort')
    if tp not in ports and tp not in ports.values():
        p.append(f'Service: targetPort {tp!r} is not a port of the container')
    # Readiness (and start-up) on /healthz, which fails while the store is unreachable; liveness on /livez, which
    # never touches the store (a database outage must not restart every replica).
    for probe, path in (('readinessProbe', '/healthz'), ('livenessProbe', '/livez'), ('startupProbe', '/healthz')):
        g = (c.get(probe) or {}).get('httpGet') or {}
        if g.get('path') != path or (g.get('port') not in ports and g.get('port') not in ports.values()):
            p.append(f'Deployment: {probe} is not an HTTP GET of {path} on the container\'s port')
    res = c.get('resources') or {}
    for k in ('cpu', 'memory'):
        req, lim = (res.get('requests') or {}).get(k), (res.get('limits') or {}).get(k)
        if req is None or lim is None:
            p.append(f'Deployment: resources.requests and .limits need {k}')
        elif quantity(req) > quantity(lim):
            p.append(f'Deployment: {k} request {req} exceeds its limit {lim}')
    psc, csc = pod.get('securityContext') or {}, c.get('securityContext') or {}
    if psc.get('runAsNonRoot') is not True or psc.get('runAsUser') != facts['uid']:
        p.append(f'Deployment: runAsNonRoot with runAsUser {facts["uid"]} (the image\'s user) expected')
    if csc.get('readOnlyRootFilesystem') is not True or csc.get('allowPrivilegeEscalation') is not False:
        p.append('Deployment: readOnlyRootFilesystem true and allowPrivilegeEscalation false expected')
    if 'ALL' not in ((csc.get('capabilities') or {}).get('drop') or []):
        p.append('Deployment: capabilities drop ALL expected')
    # With a read-only root, the data directory and /tmp must be mounted volumes.
    mounts = {m['mountPath']: m for m in c.get('volumeMounts') or []}
    vols = {v['name']: v for v in pod.get('volumes') or []}
    for path in (facts['data_dir'], '/tmp'):
        m = mounts.get(path)
        if not m or m.get('readOnly') or m['name'] not in vols:
            p.append(f'Deployment: {path} is not a writable volume (the root file system is read-only)')
    # Secret references resolve to keys of the Secret template.
    name = sec['metadata']['name']
    keys = set((sec.get('stringData') or {}).keys()) | set((sec.get('data') or {}).keys())
    env = {e['name']: e for e in c.get('env') or []}
    refs = []
    for e in env.values():
        r = (e.get('valueFrom') or {}).get('secretKeyRef')
        if r:
            refs.append((f'env {e["name"]}', r.get('name'), r.get('key')))
    for v in vols.values():
        s = v.get('secret')
        if s:
            for it in s.get('items') or [{'key': k} for k in keys]:
                refs.append((f'volume {v["name"]}', s.get('secretName'), it.get('key')))
    for what, n, k in refs:
        if n != name or k not in keys:
            p.append(f'Deployment: {what} refers to Secret {n!r} key {k!r}; the template has {name!r} with {sorted(keys)}')
    db = env.get('CYCLO_DATABASE', {})
    if 'value' in db or not ((db.get('valueFrom') or {}).get('secretKeyRef')):
        p.append('Deployment: CYCLO_DATABASE must come from the Secret (it holds the password)')
    tokens = env.get('CYCLO_TOKENS_FILE', {}).get('value', '')
    secret_files = {os.path.join(mounts[m]['mountPath'], it['path'])
                    for m in mounts for v in [vols.get(mounts[m]['name'], {})] if v.get('secret')
                    for it in v['secret'].get('items') or []}
    if tokens not in secret_files:
        p.append(f'Deployment: CYCLO_TOKENS_FILE {tokens!r} is not a file of the mounted Secret {sorted(secret_files)}')
    threads = env.get('CYCLO_THREADS', {}).get('value')
    if threads and int(threads) > quantity((res.get('limits') or {}).get('cpu', 0)):
        p.append(f'Deployment: CYCLO_THREADS {threads} exceeds the CPU limit')
    # The template holds placeholders, never a value that could be a real one.
    for k, v in (sec.get('stringData') or {}).items():
        if not re.search(r'<[A-Z][A-Z-]*>', v):
            p.append(f'Secret template: {k} has no <PLACEHOLDER>')
    uri = URI.match((sec.get('stringData') or {}).get('database-uri', ''))
    if not uri or not re.fullmatch(r'<[A-Z-]+>', uri['password']):
        p.append('Secret template: database-uri\'s password is not a <PLACEHOLDER>')
    if sec.get('data'):
        p.append('Secret template: "data" holds base64 values; a template keeps placeholders in stringData')
    # kubectl apply -k applies the manifests, not the unfilled Secret.
    res_files = kus.get('resources') or []
    for r in res_files:
        if r not in docs:
            p.append(f'{kf}: resource {r} is not in docker/k8s')
    for f, ds in docs.items():
        if f != kf and f not in res_files and not any(d.get('kind') == 'Secret' for d in ds):
            p.append(f'{kf}: {f} is not listed')
    if any(any(d.get('kind') == 'Secret' for d in docs[r]) for r in res_files if r in docs):
        p.append(f'{kf}: lists the Secret template')
    return p


def k8s_docs():
    d = os.path.join(SOURCE, 'docker/k8s')
    return {f: load_all(os.path.join('docker/k8s', f)) for f in sorted(os.listdir(d)) if f.endswith('.yaml')}


def service_help():
    exe = os.path.join(BIN, 'cyclo-service')
    if not os.access(exe, os.X_OK):
        return None
    return subprocess.run([exe, '--help'], capture_output=True, text=True, check=True).stdout


class Repository(unittest.TestCase):
    """The repository's own files."""

    def setUp(self):
        self.compose = load_yaml('docker/compose.yaml')
        self.docs = k8s_docs()

    def test_compose_structure(self):
        self.assertEqual(compose_schema(self.compose), [])

    def test_compose_scaled_profile(self):
        self.assertEqual(compose_deployment(self.compose), [])

    def test_k8s_manifests(self):
        self.assertEqual(k8s_manifests(self.docs, self.compose), [])

    def test_environment_names_are_the_service_own(self):
        # Every CYCLO_ variable the deployment sets is one cyclo-service documents (so none is silently ignored).
        text = service_help()
        if text is None:
            self.skipTest(f'no cyclo-service in {BIN}')
        names = set()
        for s in self.compose['services'].values():
            names |= {k for k in (s.get('environment') or {}) if k.startswith('CYCLO_')}
        names |= {k for k in env_file('docker/scaled.env.example') if k.startswith('CYCLO_')}
        dep = next(d for ds in self.docs.values() for d in ds if d.get('kind') == 'Deployment')
        names |= {e['name'] for e in dep['spec']['template']['spec']['containers'][0]['env']}
        missing = sorted(n for n in names if f'env {n}\n' not in text)
        self.assertEqual(missing, [], 'not in cyclo-service --help')

    def test_compose_config_with_a_compose_implementation(self):
        # `docker compose` (the plugin) or docker-compose (Debian's, 1.29), where one is installed: its own
        # parser and schema validate the file, with and without the profile. It reads the env file, so the
        # check runs on a copy of docker/ with the example as scaled.env (never the tree's own).
        tools = []
        if shutil.which('docker') and subprocess.run(['docker', 'compose', 'version'], capture_output=True).returncode == 0:
            tools.append(['docker', 'compose'])
        if shutil.which('docker-compose'):
            tools.append(['docker-compose'])
        if not tools:
            self.skipTest('no compose implementation installed (docker compose, docker-compose)')
        with tempfile.TemporaryDirectory() as tmp:
            shutil.copytree(os.path.join(SOURCE, 'docker'), os.path.join(tmp, 'docker'),
                            ignore=shutil.ignore_patterns('scaled.env'))
            shutil.copy(os.path.join(tmp, 'docker/scaled.env.example'), os.path.join(tmp, 'docker/scaled.env'))
            f = os.path.join(tmp, 'docker/compose.yaml')
            for tool in tools:
                for profile, services in (([], {'cyclo'}), (['--profile', 'scaled'], {'cyclo', 'postgres', 'cyclo-1', 'cyclo-2', 'cyclo-lb'})):
                    r = subprocess.run(tool + ['-f', f, *profile, 'config', '-q'], capture_output=True, text=True)
                    self.assertEqual(r.returncode, 0, f'{" ".join(tool)} {" ".join(profile)} config: {r.stderr}')
                    r = subprocess.run(tool + ['-f', f, *profile, 'config', '--services'], capture_output=True, text=True)
                    self.assertEqual(r.returncode, 0, r.stderr)
                    listed = set(r.stdout.split())
                    # docker-compose 1.x lists every service whatever the profile; the plugin only the active ones.
                    self.assertTrue(services <= listed, f'{" ".join(tool)}: {sorted(listed)}')

    def test_readme_scaling_section(self):
        readme = read('README.md')
        m = re.search(r'^## Scaling\n(.*?)(?=^## )', readme, re.S | re.M)
        self.assertIsNotNone(m, 'README has a section "## Scaling"')
        for needle in ('--profile scaled', 'docker/k8s', 'CYCLO_DATABASE', 'advisory lock', 'lease', 'pg_dump'):
            self.assertIn(needle, m[1])


class ChecksFire(unittest.TestCase):
    """Altered copies: each check names the problem it exists for."""

    def setUp(self):
        self.compose = load_yaml('docker/compose.yaml')
        self.docs = k8s_docs()

    def problems_compose(self, change):
        c = copy.deepcopy(self.compose)
        change(c)
        return compose_schema(c) + compose_deployment(c)

    def problems_k8s(self, change):
        d = copy.deepcopy(self.docs)
        change(d)
        return k8s_manifests(d, self.compose)

    def kind(self, d, kind):
        return next(x for ds in d.values() for x in ds if x.get('kind') == kind)

    def assertNamed(self, problems, needle):
        self.assertTrue(any(needle in x for x in problems), f'{needle!r} not in {problems}')

    def test_compose_types(self):
        def change(c):
            c['services']['cyclo-1']['environment']['CYCLO_THREADS'] = 2
            c['services']['cyclo-1']['healthcheck']['interval'] = '10 seconds'
            c['services']['cyclo-lb']['ports'] = ['8081']
            c['services']['postgres']['stop_grace_period'] = 60
            c['services']['cyclo']['restrat'] = 'always'
        p = self.problems_compose(change)
        for needle in ('CYCLO_THREADS: a string expected', 'interval: a duration', 'ports:', 'stop_grace_period',
                       "unknown key 'restrat'"):
            self.assertNamed(p, needle)

    def test_compose_references(self):
        def change(c):
            c['services']['cyclo-lb']['depends_on']['cyclo-3'] = {'condition': 'service_healthy'}
            c['services']['cyclo']['depends_on'] = {'postgres': {'condition': 'service_healthy'}}
            c['services']['postgres']['volumes'] = ['pgdata:/var/lib/postgresql/data']
        p = self.problems_compose(change)
        self.assertNamed(p, "no service 'cyclo-3'")
        self.assertNamed(p, "depends_on.postgres: only in profiles ['scaled']")
        self.assertNamed(p, "'pgdata' is not a volume declared")

    def test_compose_default_unchanged(self):
        p = self.problems_compose(lambda c: c['services']['cyclo'].update(volumes=['./data:/data']))
        self.assertNamed(p, 'the default service cyclo must keep')
        p = self.problems_compose(lambda c: c['services']['cyclo-2'].pop('profiles'))
        self.assertNamed(p, 'the services without a profile')

    def test_compose_inline_secret_health_and_order(self):
        def change(c):
            c['services']['cyclo-2'] = copy.deepcopy(c['services']['cyclo-2'])
            c['services']['cyclo-2']['environment']['CYCLO_DATABASE'] = 'postgresql://cyclo:pw@postgres/cyclo'
            c['services']['cyclo-2']['healthcheck']['test'] = ['CMD', 'true']
            c['services']['cyclo-2']['depends_on']['postgres']['condition'] = 'service_started'
            c['services']['cyclo-lb']['depends_on'].pop('cyclo-1')
        p = self.problems_compose(change)
        self.assertNamed(p, 'CYCLO_DATABASE is written inline')
        self.assertNamed(p, 'cyclo-2: its health check does not ask /healthz')
        self.assertNamed(p, 'cyclo-2: does not wait for postgres')
        self.assertNamed(p, 'cyclo-lb: does not wait for cyclo-1')

    def test_compose_one_replica(self):
        p = self.problems_compose(lambda c: c['services'].pop('cyclo-2'))
        self.assertNamed(p, 'replicas of cyclo:latest, expected 2')

    def test_k8s_replicas_probes_image(self):
        def change(d):
            dep = self.kind(d, 'Deployment')
            dep['spec']['replicas'] = 1
            c = dep['spec']['template']['spec']['containers'][0]
            c['readinessProbe']['httpGet']['path'] = '/'
            c['image'] = 'cyclo:1'
            c['resources']['requests']['memory'] = '4Gi'
        p = self.problems_k8s(change)
        for needle in ('replicas 1', 'readinessProbe', "image 'cyclo:1'", 'memory request 4Gi exceeds'):
            self.assertNamed(p, needle)

    def test_k8s_secret_refs(self):
        def change(d):
            self.kind(d, 'Secret')['stringData'].pop('tokens')
            c = self.kind(d, 'Deployment')['spec']['template']['spec']['containers'][0]
            next(e for e in c['env'] if e['name'] == 'CYCLO_DATABASE')['valueFrom']['secretKeyRef']['key'] = 'uri'
        p = self.problems_k8s(change)
        self.assertNamed(p, "key 'uri'")
        self.assertNamed(p, "volume tokens refers to Secret 'cyclo' key 'tokens'")

    def test_k8s_secret_template_placeholders(self):
        def change(d):
            self.kind(d, 'Secret')['stringData']['database-uri'] = 'postgresql://cyclo:hunter2@db:5432/cyclo'
        self.assertNamed(self.problems_k8s(change), 'database-uri has no <PLACEHOLDER>')

    def test_k8s_security(self):
        def change(d):
            pod = self.kind(d, 'Deployment')['spec']['template']['spec']
            pod['securityContext']['runAsUser'] = 0
            pod['containers'][0]['securityContext']['readOnlyRootFilesystem'] = False
            pod['containers'][0]['volumeMounts'] = [m for m in pod['containers'][0]['volumeMounts'] if m['mountPath'] != '/tmp']
        p = self.problems_k8s(change)
        self.assertNamed(p, 'runAsNonRoot')
        self.assertNamed(p, 'readOnlyRootFilesystem')
        self.assertNamed(p, '/tmp is not a writable volume')

    def test_k8s_selector_and_kustomization(self):
        def change(d):
            self.kind(d, 'Service')['spec']['selector'] = {'app': 'other'}
            self.kind(d, 'Kustomization')['resources'].append('secret.yaml')
        p = self.problems_k8s(change)
        self.assertNamed(p, 'Service selector')
        self.assertNamed(p, 'lists the Secret template')


if __name__ == '__main__':
    unittest.main(argv=[sys.argv[0], '-v'])
