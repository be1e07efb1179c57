// Shared by the two pages: element lookup and building, the token field, and running an action with its
// buttons held and its outcome shown next to it (never only at the top of a long page).
import {setTokenSource, problemText} from './lib/api.js';
import {placeProblem, setError} from './lib/forms.js';

export const $ = (id) => document.getElementById(id);

/// An element: el('td', {class: 'x', text: 'y'}, child, ...).
export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'text') e.textContent = v;
    else if (k === 'class') e.className = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else if (k === 'dataset') Object.assign(e.dataset, v);
    else e.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children) if (c !== null && c !== undefined) e.append(c);
  return e;
}

export function cell(tr, text, cls) {
  const td = document.createElement('td');
  td.textContent = text;
  if (cls) td.className = cls;
  tr.appendChild(td);
  return td;
}

export function headCell(tr, text, attrs) {
  const th = document.createElement('th');
  th.textContent = text;
  for (const [k, v] of Object.entries(attrs || {})) th.setAttribute(k, v);
  tr.appendChild(th);
  return th;
}

export function link(href, text, opts = {}) {
  const a = document.createElement('a');
  a.href = href;
  a.textContent = text;
  if (opts.download) a.setAttribute('download', '');
  if (opts.blank) { a.target = '_blank'; a.rel = 'noopener'; }
  if (opts.cls) a.className = opts.cls;
  if (opts.label) a.setAttribute('aria-label', opts.label);
  return a;
}

/// The page's token field feeds every request.
export function useTokenField(input) {
  setTokenSource(() => input.value);
}

/// Shows text in a status element (class ok, bad or busy), or hides it when text is empty.
export function status(elm, text, kind = 'bad') {
  if (!elm) return;
  elm.textContent = text || '';
  elm.hidden = !text;
  elm.classList.toggle('bad', kind === 'bad');
  elm.classList.toggle('ok', kind === 'ok');
  elm.classList.toggle('busy', kind === 'busy');
  elm.classList.toggle('warn', kind === 'warn');
}

/// An error about one field of the page (a file that is not a CSV table, a list that is not numbers):
/// `act` shows it beside that field.
export class FieldError extends Error {
  constructor(field, message) {
    super(message);
    this.field = field;
  }
}

/// Runs fn with `buttons` disabled (aria-busy) until it settles. A failure is shown next to the fields its
/// problem names (under `fields`) and as a sentence in `where` (the status element beside the action).
/// Resolves to fn's result, or undefined after a failure; `after` runs last (it recomputes which buttons
/// can work now); onProblem(problem) sees a service problem first (e.g. to show a cam's check report).
export async function act(fn, {buttons = [], where = null, fields = null, busyText = '', after = null, onProblem = null} = {}) {
  const held = buttons.filter((b) => b && !b.disabled);
  for (const b of held) { b.disabled = true; b.setAttribute('aria-busy', 'true'); }
  if (where) status(where, busyText, 'busy');
  try {
    const out = await fn();
    if (where && where.classList.contains('busy')) status(where, '');
    return out;
  } catch (e) {
    const problem = e.problem || {detail: e.message};
    let marked = [];
    if (onProblem && e.problem) onProblem(e.problem);
    // A cam failing its checks names /cam; its report (shown by onProblem) says what to change.
    if (fields && e.problem && !e.problem.report) marked = placeProblem(e.problem, fields).marked;
    if (e.field) {
      setError(e.field, e.message);
      marked = [e.field];
      e.field.scrollIntoView({block: 'center'});
      if (e.field.matches('input, select, textarea')) e.field.focus({preventScroll: true});
    }
    const text = e.problem ? problemText(e.problem) : e.message;
    if (!where) throw e;
    // The message stands beside its field; the status beside the button only points there.
    status(where, marked.length ? `Not done: ${marked.length > 1 ? `${marked.length} fields need` : 'a field needs'} attention (marked${e.field ? '' : ' with what the service expects'}).` : text, 'bad');
    where.dataset.pointer = problem.pointer || '';
    if (!marked.length) where.scrollIntoView({block: 'nearest'});
    return undefined;
  } finally {
    for (const b of held) { b.disabled = false; b.removeAttribute('aria-busy'); }
    if (after) after();
  }
}
