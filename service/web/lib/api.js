// The one way the pages call the service: JSON in and out (every POST carries a JSON body with
// Content-Type: application/json), the bearer token of the page's token field, and RFC 9457 problem
// documents turned into ProblemError with a plain-language text for people.

let tokenSource = () => '';

/// Where the bearer token comes from (the page's token field).
export function setTokenSource(fn) { tokenSource = fn; }

function authHeaders(extra) {
  const headers = {...extra};
  const token = (tokenSource() || '').trim();
  if (token) headers.Authorization = 'Bearer ' + token;
  return headers;
}

export class ProblemError extends Error {
  constructor(problem) {
    super(problemText(problem));
    this.problem = problem;
    this.status = problem.status;
  }
}

/// Calls the service; resolves to the JSON document (null for 204), rejects with ProblemError.
/// A POST without a body sends {} so that every POST is JSON. `headers`: more request headers (Prefer).
export async function call(method, url, body, {headers: more = {}} = {}) {
  const m = method.toUpperCase();
  const send = body !== undefined ? body : (m === 'POST' || m === 'PUT' || m === 'PATCH' ? {} : undefined);
  const headers = authHeaders({Accept: 'application/json', ...more});
  if (send !== undefined) headers['Content-Type'] = 'application/json';
  let res;
  try {
    res = await fetch(url, {method: m, headers, body: send === undefined ? undefined : JSON.stringify(send)});
  } catch (e) {
    throw new ProblemError({status: 0, title: 'Network error', detail: `the service did not answer (${e.message})`});
  }
  const text = await res.text();
  let doc = null;
  try { doc = text ? JSON.parse(text) : null; } catch { doc = null; }
  if (!res.ok) {
    throw new ProblemError(doc && typeof doc === 'object' ? doc
      : {status: res.status, title: res.statusText, detail: `HTTP ${res.status}${text ? ': ' + text.slice(0, 200) : ''}`});
  }
  return doc;
}

/// A file's bytes (an STL), with the token; rejects with ProblemError.
export async function fetchBytes(url) {
  let res;
  try {
    res = await fetch(url, {headers: authHeaders({})});
  } catch (e) {
    throw new ProblemError({status: 0, title: 'Network error', detail: `the service did not answer (${e.message})`});
  }
  if (!res.ok) {
    let doc = null;
    try { doc = await res.json(); } catch { doc = null; }
    throw new ProblemError(doc || {status: res.status, title: res.statusText, detail: `HTTP ${res.status}`});
  }
  return new Uint8Array(await res.arrayBuffer());
}

// ---------- problems in plain language ----------

// The "got" of an Error ("number 2.5", "null null", "absent", "\"abc\"") as a person would say it.
export function gotText(got) {
  if (got === undefined || got === null) return '';
  const g = String(got).trim();
  if (g === '' || g === 'absent') return 'nothing';
  if (/^null( null)?$/.test(g)) return 'nothing';
  const typed = /^(number|integer|string|boolean|array|object) (.*)$/s.exec(g);
  const v = typed ? typed[2] : g;
  if (typed && typed[1] === 'array') return 'a list';
  if (typed && typed[1] === 'object') return 'a group of values';
  return v.length > 60 ? v.slice(0, 57) + '…' : v;
}

/// One Error of a problem (code, pointer, message, expected, got) as a sentence for the field it names.
export function fieldErrorText(e) {
  const got = gotText(e.got);
  switch (e.code) {
    case 'missing_field': return `Needed: ${e.expected || 'a value'}.`;
    case 'unknown_field': return 'The service does not take this value.';
    case 'wrong_type': return `Expected ${e.expected || 'another kind of value'}${got ? `, not ${got}` : ''}.`;
    case 'out_of_range':
    case 'invalid_value':
    case 'conflicting_fields':
    case 'infeasible':
      if (e.expected) return `Expected ${e.expected}${got && got !== 'nothing' ? `; you gave ${got}` : ''}.`;
      break;
    default: break;
  }
  // The message without the pointer it starts with.
  const m = String(e.message || '').replace(/^\/[^:]*:\s*/, '');
  return m ? m[0].toUpperCase() + m.slice(1) : 'This value was refused.';
}

/// A problem document as one plain sentence (no status line, no JSON pointers).
export function problemText(p) {
  if (!p || typeof p !== 'object') return 'The request failed.';
  if (p.status === 0) return `The service did not answer: ${String(p.detail || '').replace(/^the service did not answer \((.*)\)$/, '$1')}.`;
  if (p.report && Array.isArray(p.report.checks)) {
    const failed = p.report.checks.filter((c) => c.passed === false);
    return `The cam fails ${failed.length} manufacturability check${failed.length === 1 ? '' : 's'}: ` +
      failed.map((c) => c.name.replace(/_/g, ' ')).join(', ') + '.';
  }
  if (Array.isArray(p.errors) && p.errors.length) return p.errors.map(fieldErrorText).join(' ');
  const detail = String(p.detail || p.title || 'the request failed').replace(/^\/[^:\s]*:\s*/, '');
  const s = detail[0].toUpperCase() + detail.slice(1);
  const prefix = p.status === 401 ? 'The service needs an API token (enter it under Access): '
    : p.status === 403 ? 'This API token may not do that: '
    : p.status === 503 || p.status === 429 ? 'The service is busy; try again in a moment: ' : '';
  return prefix + (prefix ? s[0].toLowerCase() + s.slice(1) : s) + (/[.!?]$/.test(s) ? '' : '.');
}
