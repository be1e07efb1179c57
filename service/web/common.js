// Shared by the cyclo pages: element lookup and the one way they call the service (bearer token from
// the page's token field, JSON in and out, problem documents turned into ProblemError).
'use strict';

const $ = (id) => document.getElementById(id);
const SVG_NS = 'http://www.w3.org/2000/svg';

class ProblemError extends Error {
  constructor(problem) {
    super(problem.detail || problem.title || 'request failed');
    this.problem = problem;
  }
}

async function call(method, url, body) {
  const headers = {Accept: 'application/json'};
  const token = $('token').value.trim();
  if (token) headers.Authorization = 'Bearer ' + token;
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  let res;
  try {
    res = await fetch(url, {method, headers, body: body === undefined ? undefined : JSON.stringify(body)});
  } catch (e) {
    throw new ProblemError({title: 'Network error', detail: 'the service did not answer (' + e.message + ')'});
  }
  const text = await res.text();
  let doc = null;
  try { doc = text ? JSON.parse(text) : null; } catch (e) { doc = null; }
  if (!res.ok) {
    throw new ProblemError(doc && typeof doc === 'object' ? doc
      : {status: res.status, title: res.statusText, detail: 'HTTP ' + res.status});
  }
  return doc;
}
