// SPDX-License-Identifier: MIT
// The page: hash routes (#/, #/submit, #/studies/N, #/runs/N, #/databases, #/databases/N) over
// the REST API only, so that it works as static files. Each view builds its DOM from API data
// (never from HTML strings, since names and documents are user input) and is handed a Lifetime
// whose end (the next route) closes its event stream, timers, requests and plots. Live updates
// come from Server-Sent Events; a slow poll covers a stream that the server refused (its cap on
// clients) or that is reconnecting.

import { HISTORY_QUANTITIES, OverlayPlot, colourOf } from './plots.js';
import { CL_DELTA_OF_PHI, CL_OF_PHI, POINTS_CL_OF_PHI, hysteresisBands, pointSeries, tableSeries }
  from './databases.js';
import { SurfaceMap } from './surface.js';
import { jsonSpans, spanOf } from './json_spans.js';

const EVENT_TYPES = ['study.submitted', 'study.cancelled', 'study.resumed', 'run.started',
  'run.progress', 'run.checkpoint', 'run.succeeded', 'run.failed', 'run.released',
  'run.expired', 'run.retry', 'run.dead', 'run.cancelled', 'run.requeued', 'run.classified'];
const POLL_MS = 5000;

// ---- DOM and formatting -------------------------------------------------------------------

function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attrs)) {
    if (value === undefined || value === null || value === false) continue;
    if (key.startsWith('on')) node.addEventListener(key.slice(2), value);
    else if (key === 'class') node.className = value;
    else node.setAttribute(key, value === true ? '' : value);
  }
  node.append(...children.flat(Infinity).filter((c) => c !== null && c !== undefined)
    .map((c) => (c instanceof Node ? c : String(c))));
  return node;
}

function num(value, digits = 3) {
  if (value === null || value === undefined) return '–';
  const text = Number(value).toFixed(digits);
  const trimmed = digits > 0 ? text.replace(/\.?0+$/, '') : text;
  return trimmed === '-0' ? '0' : trimmed;  // a tiny negative value rounded away
}

// Aerodynamic coefficients span orders of magnitude (a C_l of 1e-6 at a symmetric point, C_L near
// 1): significant digits, not decimals.
function sig(value, digits = 4) {
  if (value === null || value === undefined) return '–';
  return Number(value).toPrecision(digits);
}

function yesNo(flag) {
  return flag ? 'yes' : 'no';
}

function when(unixSeconds) {
  return unixSeconds ? new Date(unixSeconds * 1000).toLocaleString() : '–';
}

function duration(seconds) {
  if (seconds === null || seconds === undefined) return '–';
  const s = Math.round(seconds);
  if (s < 60) return `${s} s`;
  if (s < 3600) return `${Math.floor(s / 60)} min ${s % 60} s`;
  return `${Math.floor(s / 3600)} h ${Math.floor((s % 3600) / 60)} min`;
}

// The short name of a case path: its last segment ("numerics.dissipation.vis4" -> "vis4").
function shortName(path) {
  return path.slice(path.lastIndexOf('.') + 1);
}

function parameterText(parameters) {
  return Object.entries(parameters || {}).map(([k, v]) => `${shortName(k)}=${v}`).join(', ');
}

function table(headers) {
  const tbody = el('tbody');
  const node = el('table', {},
    el('thead', {}, el('tr', {}, headers.map((h) => el('th', { scope: 'col' }, h)))),
    tbody);
  return { node, tbody };
}

// Rows keyed by id, created once and updated cell by cell, so that a live update neither
// flickers nor takes the keyboard focus away from a link in the table.
function updateRows(tbody, items, keyOf, cellsOf) {
  const existing = new Map([...tbody.rows].map((r) => [r.dataset.key, r]));
  items.forEach((item, n) => {
    const key = String(keyOf(item));
    let row = existing.get(key);
    if (!row) {
      row = el('tr', { 'data-key': key });
      existing.set(key, row);
    }
    if (tbody.rows[n] !== row) tbody.insertBefore(row, tbody.rows[n] || null);
    const cells = cellsOf(item);
    cells.forEach((content, c) => {
      const node = content instanceof Node ? content : document.createTextNode(String(content));
      let td = row.cells[c];
      if (!td) td = row.appendChild(el('td'));
      if (td.textContent !== node.textContent || td.childNodes.length === 0) {
        td.replaceChildren(node);
      }
    });
  });
  for (const row of [...tbody.rows].slice(items.length)) row.remove();
}

function stateBadge(state) {
  return el('span', { class: `state state-${state}`, 'data-state': state }, state);
}

// A run that builds an aerodynamic database: steady points, no roll history.
function isDatabase(run) {
  return run.engine === 'database';
}

// A database run has no time to report: its steps are the items (steady points, then the damping
// identification) it has done.
function progressCell(run) {
  const pct = Math.round(100 * (run.progress || 0));
  return el('span', { class: 'progress-cell' },
    el('progress', { max: 100, value: pct, 'aria-label': `${pct} %` }),
    isDatabase(run) ? ` item ${run.step} / ${run.steps_total}`
      : ` τ ${num(run.tau, 1)} / ${num(run.tau_end, 1)}`);
}

// A message that outlives the navigation it comes with (route() shows it once).
let flash = '';

function navigate(hash, message) {
  flash = message;
  location.hash = hash;
}

function setStatus(text, isError = false) {
  const status = document.getElementById('status');
  status.textContent = text;
  status.classList.toggle('error', isError);
}

// ---- the API ------------------------------------------------------------------------------

class ApiProblem extends Error {
  constructor(status, problem) {
    super(problem.detail || problem.title || `HTTP ${status}`);
    this.status = status;
    this.problem = problem;
  }
}

const tokenInput = document.getElementById('token');
tokenInput.value = sessionStorage.getItem('rollsim-token') || '';
tokenInput.addEventListener('change', () => sessionStorage.setItem('rollsim-token', tokenInput.value));
document.getElementById('token-form').addEventListener('submit', (e) => {
  e.preventDefault();
  sessionStorage.setItem('rollsim-token', tokenInput.value);
});

async function api(path, { method = 'GET', body, headers = {}, signal } = {}) {
  const h = { Accept: 'application/json', ...headers };
  if (method !== 'GET' && tokenInput.value) h.Authorization = `Bearer ${tokenInput.value}`;
  if (body !== undefined) h['Content-Type'] = 'application/json';
  const response = await fetch(path, { method, body, headers: h, signal });
  const text = await response.text();
  let data = null;
  try {
    data = text ? JSON.parse(text) : null;
  } catch {
    data = { detail: text };
  }
  if (!response.ok) throw new ApiProblem(response.status, data || {});
  return { status: response.status, data };
}

// Every item of a paginated collection.
async function allItems(path, signal) {
  const items = [];
  const join = path.includes('?') ? '&' : '?';
  for (let token = null; ;) {
    const page = (await api(`${path}${join}page_size=1000${token ? `&page_token=${token}` : ''}`,
      { signal })).data;
    items.push(...page.items);
    if (!page.next_page_token) return items;
    token = page.next_page_token;
  }
}

// ---- view lifetimes -----------------------------------------------------------------------

class Lifetime {
  constructor() {
    this.controller = new AbortController();
    this.enders = [];
  }

  get signal() {
    return this.controller.signal;
  }

  get ended() {
    return this.signal.aborted;
  }

  onEnd(fn) {
    this.enders.push(fn);
  }

  every(ms, fn) {
    const id = setInterval(fn, ms);
    this.onEnd(() => clearInterval(id));
  }

  // fn at most once per `ms`, the last call never lost.
  throttled(ms, fn) {
    let timer = null;
    this.onEnd(() => clearTimeout(timer));
    return () => {
      if (timer === null) timer = setTimeout(() => { timer = null; fn(); }, ms);
    };
  }

  events(query, handler) {
    const source = new EventSource(`api/events/stream?${query}`);
    for (const type of EVENT_TYPES) {
      source.addEventListener(type, (e) => handler(type, JSON.parse(e.data)));
    }
    this.onEnd(() => source.close());
  }

  end() {
    this.controller.abort();
    for (const fn of this.enders) fn();
  }
}

// Runs `task`, reporting a failure in the status line unless the view has ended meanwhile.
function guarded(life, task) {
  return async (...args) => {
    try {
      await task(...args);
    } catch (e) {
      if (!life.ended && e.name !== 'AbortError') setStatus(e.message, true);
    }
  };
}

// Answers can overtake one another: `latest()` gives a request a check that is true while no later
// request has been made, so that a slow answer does not replace a newer one.
function latest() {
  let asked = 0;
  return () => {
    const mine = ++asked;
    return () => mine === asked;
  };
}

// ---- roll histories, fetched once and then appended to --------------------------------------

class HistoryStore {
  constructor(life, onChange) {
    this.life = life;
    this.onChange = onChange;
    this.runs = new Map();
  }

  entry(runId) {
    if (!this.runs.has(runId)) {
      this.runs.set(runId, {
        lastStep: -1, busy: false, again: false,
        tau: [], phi: [], dphi: [], Cl: [], delta: [], port: [], starboard: [],
      });
    }
    return this.runs.get(runId);
  }

  // A new attempt may have resumed from an earlier checkpoint: start the history afresh.
  reset(runId) {
    this.runs.delete(runId);
    this.fetch(runId);
  }

  // Coalesces requests: a burst of progress events (a replay, a fast run) costs one fetch.
  async fetch(runId) {
    const h = this.entry(runId);
    if (h.busy) {
      h.again = true;
      return;
    }
    h.busy = true;
    try {
      const { data } = await api(`api/runs/${runId}/history?after_step=${h.lastStep}`,
        { signal: this.life.signal });
      if (this.runs.get(runId) !== h) return;
      for (const r of data.rows) {
        h.tau.push(r.tau);
        h.phi.push(r.phi_deg);
        h.dphi.push(r.dphi_dtau);
        h.Cl.push(r.Cl);
        h.delta.push(r.delta_deg);
        h.port.push(r.breakdown_port_x);
        h.starboard.push(r.breakdown_starboard_x);
        h.lastStep = r.step;
      }
      if (data.rows.length > 0) this.onChange();
    } catch (e) {
      if (e.name !== 'AbortError') setStatus(e.message, true);
    } finally {
      h.busy = false;
      if (h.again && !this.life.ended) {
        h.again = false;
        this.fetch(runId);
      }
    }
  }

  // For tests and the console: the plotted arrays of every run.
  exposed() {
    const series = {};
    for (const [id, h] of this.runs) {
      series[id] = { tau: h.tau, phi: h.phi, dphi: h.dphi, Cl: h.Cl, delta: h.delta };
    }
    return series;
  }
}

function plotGrid(life, quantities) {
  const grid = el('div', { class: 'plots' });
  const plots = new Map();
  for (const q of quantities) {
    const box = el('figure', { class: 'plot', 'data-quantity': q.key });
    grid.append(box);
    plots.set(q.key, new OverlayPlot(box, q));
  }
  life.onEnd(() => plots.forEach((p) => p.destroy()));
  return { grid, plots };
}

// ---- outcome tables -------------------------------------------------------------------------

function outcomeLabel(o) {
  const where = o.kind === 'end' ? 'end' : `hold ${o.segment ?? ''}`.trim();
  const eq = o.phi_eq_deg === null || o.phi_eq_deg === undefined ? '' : ` φeq ${num(o.phi_eq_deg, 2)}°`;
  return `${where}: ${o.classification}${eq}`;
}

// Steps whose inner cycles ran out may have stopped short of their convergence: flagged.
function innerLimitText(count, steps, maxCycles) {
  const text = `${count ?? 0} of ${steps} (at ${maxCycles} cycles)`;
  return count > 0 ? el('span', { class: 'inner-limit' }, text) : text;
}

function outcomeTable(withRun) {
  const headers = [...(withRun ? ['Run', 'Parameters'] : []), 'Kind', 'τ window', 'δ [deg]',
    'Classification', 'Branch', 'φ_eq [deg]', 'Breakdown port / starboard [x/c_r]', 'Rule'];
  const t = table(headers);
  t.node.classList.add('outcomes');
  return {
    node: t.node,
    update(outcomes) {
      updateRows(t.tbody, outcomes, (o) => `${o.run_id}-${o.kind}-${o.segment}`, (o) => [
        ...(withRun ? [el('a', { href: `#/runs/${o.run_id}` }, `#${o.run_id}`),
          parameterText(o.parameters)] : []),
        o.kind === 'end' ? 'end' : `hold ${o.segment}`,
        `${num(o.tau_start, 1)} – ${num(o.tau_end, 1)}`,
        num(o.delta_deg, 2),
        el('span', { class: `classification cls-${o.classification}` }, o.classification),
        o.branch,
        num(o.phi_eq_deg, 2),
        `${num(o.breakdown_port_x)} / ${num(o.breakdown_starboard_x)}`,
        el('span', { class: 'rule' }, o.rule,
          o.figures?.steps_at_inner_max_cycles > 0 ? el('span', { class: 'inner-limit' },
            ` (${o.figures.steps_at_inner_max_cycles} of ${o.figures.samples} steps used all ` +
            'inner cycles)') : null),
      ]);
    },
  };
}

// ---- #/ : the studies --------------------------------------------------------------------------

function countsText(counts) {
  return el('span', { class: 'counts' }, Object.entries(counts).filter(([, n]) => n > 0)
    .map(([state, n]) => el('span', { class: `count state-${state}` }, `${n} ${state}`)));
}

function studiesView(root, life) {
  const t = table(['Study', 'Engine', 'Method', 'Runs by state', 'Progress', 'Created']);
  const empty = el('p', { class: 'hint', hidden: true }, 'No studies yet. ',
    el('a', { href: '#/submit' }, 'Submit one.'));
  root.append(el('h1', {}, 'Studies'),
    el('p', {}, el('a', { href: '#/submit', class: 'button' }, 'Submit a study')), t.node, empty);
  const refresh = guarded(life, async () => {
    const studies = await allItems('api/studies', life.signal);
    empty.hidden = studies.length > 0;
    updateRows(t.tbody, studies.slice().reverse(), (s) => s.id, (s) => [
      el('a', { href: `#/studies/${s.id}` }, `#${s.id} ${s.name}`),
      s.engine,
      s.method || '–',
      countsText(s.counts),
      el('span', { class: 'progress-cell' },
        el('progress', { max: 100, value: Math.round(100 * s.progress) }),
        ` ${Math.round(100 * s.progress)} %`),
      when(s.created_at),
    ]);
  });
  refresh();
  life.every(POLL_MS, refresh);
}

// ---- #/submit -----------------------------------------------------------------------------------

// A fresh key for every edit of the text: a double click or a retry of the same text is the same
// submission, an edited text a new one.
function newIdempotencyKey() {
  const bytes = crypto.getRandomValues(new Uint8Array(16));
  return `web-${[...bytes].map((b) => b.toString(16).padStart(2, '0')).join('')}`;
}

// The study text with each offending value marked and its errors written after it.
function annotatedText(text, errors) {
  let spans;
  try {
    spans = jsonSpans(text);
  } catch (e) {
    return el('p', { class: 'hint' }, e.message);
  }
  const marks = new Map();  // start offset -> {end, errors}
  for (const error of errors) {
    const found = spanOf(spans, error.path);
    if (!found) continue;
    const [start, end] = found.span;
    const mark = marks.get(start) || { end, errors: [] };
    mark.end = Math.max(mark.end, end);
    mark.errors.push(error);
    marks.set(start, mark);
  }
  const pre = el('pre', { class: 'annotated' });
  let at = 0;
  for (const start of [...marks.keys()].sort((a, b) => a - b)) {
    if (start < at) continue;  // inside a value already marked
    const mark = marks.get(start);
    pre.append(text.slice(at, start),
      el('mark', { class: 'error-value', title: mark.errors.map((e) => e.detail).join('; ') },
        text.slice(start, mark.end)),
      el('span', { class: 'error-note' },
        mark.errors.map((e) => ` ◀ ${e.path}: ${e.detail}`).join('')));
    at = mark.end;
  }
  pre.append(text.slice(at));
  return pre;
}

function submitView(root, life) {
  const select = el('select', { id: 'bundled' }, el('option', { value: '' }, '— choose —'));
  const textarea = el('textarea', {
    id: 'study-text', rows: 26, spellcheck: 'false', autocomplete: 'off',
    'aria-describedby': 'study-errors',
  });
  const button = el('button', { type: 'submit' }, 'Submit');
  const errorList = el('ul', { class: 'error-list' });
  const errorPanel = el('section', { id: 'study-errors', class: 'errors', hidden: true,
    'aria-live': 'assertive' },
  el('h2', {}, 'The study was refused'), el('p', { class: 'error-detail' }), errorList,
  el('div', { class: 'annotated-box' }));
  const form = el('form', { class: 'submit-form' },
    el('div', { class: 'field' }, el('label', { for: 'bundled' }, 'Start from a bundled study'),
      select),
    el('div', { class: 'editor' },
      el('div', { class: 'field' }, el('label', { for: 'study-text' }, 'Study JSON'), textarea),
      errorPanel),
    el('div', { class: 'actions' }, button));
  root.append(el('h1', {}, 'Submit a study'),
    el('p', { class: 'hint' }, 'A study is a base case and a method that varies some of its ' +
      'parameters (schema/study.schema.json). The server validates it before anything is queued.'),
    form);

  let key = newIdempotencyKey();
  let bundled = [];
  textarea.addEventListener('input', () => { key = newIdempotencyKey(); });
  select.addEventListener('change', () => {
    const chosen = bundled.find((b) => b.file === select.value);
    if (!chosen) return;
    textarea.value = JSON.stringify(chosen.document, null, 2);
    key = newIdempotencyKey();
    errorPanel.hidden = true;
  });
  guarded(life, async () => {
    bundled = (await api('api/bundled-studies', { signal: life.signal })).data.studies;
    select.append(...bundled.map((b) => el('option', { value: b.file }, b.file)));
  })();

  const showErrors = (problem) => {
    const errors = problem.errors || [];
    const detail = errorPanel.querySelector('.error-detail');
    detail.textContent = problem.detail || problem.title;
    detail.hidden = errors.length > 0;
    errorList.replaceChildren(...errors.map((e) => el('li', {},
      el('button', {
        type: 'button', class: 'error-path link-like',
        onclick: () => selectPath(textarea, e.path),
        title: 'Select it in the text',
      }, e.path),
      ' ', el('span', { class: 'error-text' }, e.detail))));
    const annotated = annotatedText(textarea.value, errors);
    errorPanel.querySelector('.annotated-box').replaceChildren(annotated);
    errorPanel.hidden = false;
    const mark = annotated.querySelector('mark');
    if (mark) annotated.scrollTop = mark.offsetTop - annotated.clientHeight / 2;
  };

  form.addEventListener('submit', guarded(life, async (event) => {
    event.preventDefault();
    if (button.disabled) return;
    button.disabled = true;
    try {
      const { status, data } = await api('api/studies', {
        method: 'POST', body: textarea.value, headers: { 'Idempotency-Key': key },
      });
      navigate(`#/studies/${data.id}`, status === 202
        ? `Study ${data.id} submitted: ${data.runs_total} runs queued.`
        : `Study ${data.id} was already submitted with this text.`);
    } catch (e) {
      if (!(e instanceof ApiProblem)) throw e;
      showErrors(e.problem);
      setStatus(`Refused (${e.status}): ${e.message}`, true);
    } finally {
      button.disabled = false;
    }
  }));
}

// Puts the text cursor on the value an error names, for fixing it.
function selectPath(textarea, path) {
  try {
    const found = spanOf(jsonSpans(textarea.value), path);
    textarea.focus();
    if (found) textarea.setSelectionRange(found.span[0], found.span[1]);
  } catch {
    textarea.focus();
  }
}

// ---- #/studies/N ---------------------------------------------------------------------------

function summaryList(pairs) {
  return el('dl', { class: 'summary' },
    pairs.map(([term, value]) => el('div', {}, el('dt', {}, term), el('dd', {}, value))));
}

function actionButton(label, life, action) {
  const button = el('button', { type: 'button' }, label);
  button.addEventListener('click', guarded(life, async () => {
    button.disabled = true;
    try {
      await action();
    } finally {
      button.disabled = false;
    }
  }));
  return button;
}

// A run's name in legends: its varied parameters, and its engine where the study's runs differ in
// engine without varying model.engine itself.
function runLabel(run, withEngine) {
  const engine = withEngine && !('model.engine' in run.parameters) ? run.engine : null;
  return [`#${run.id}`, engine, parameterText(run.parameters)].filter(Boolean).join(' ');
}

function studyView(root, life, studyId) {
  const heading = el('h1', {}, `Study ${studyId}`);
  const description = el('p', { class: 'hint' });
  const summary = el('div');
  const variablesTable = table(['Variable (case path)', 'Values', 'Runs']);
  const runsBox = el('div', { class: 'table-scroll' });
  const outcomes = outcomeTable(true);
  const { grid, plots } = plotGrid(life, HISTORY_QUANTITIES);
  const databases = databasesTable();
  const runColours = new Map();
  let runs = [];
  let variables = [];
  let multiEngine = false;

  const buttons = el('div', { class: 'actions' },
    actionButton('Cancel unfinished runs', life, async () => {
      const { data } = await api(`api/studies/${studyId}/cancel`, { method: 'POST' });
      setStatus(`Cancelled ${data.cancelled_runs} runs.`);
      refresh();
    }),
    actionButton('Resume cancelled runs', life, async () => {
      const { data } = await api(`api/studies/${studyId}/resume`, { method: 'POST' });
      setStatus(`Re-queued ${data.requeued_runs} runs.`);
      refresh();
    }));
  root.append(heading, description, summary, buttons,
    el('section', {}, el('h2', {}, 'Varied parameters'), variablesTable.node),
    el('section', {}, el('h2', {}, 'Runs'), runsBox));
  // A database run has no roll history and no outcomes, but builds a database.
  const historySections = [
    el('section', {}, el('h2', {}, 'Roll histories'),
      el('p', { class: 'hint' }, 'All runs overlaid, updated as the workers report.'), grid),
    el('section', {}, el('h2', {}, 'Equilibrium outcomes'),
      el('div', { class: 'table-scroll' }, outcomes.node)),
  ];
  const databasesSection = el('section', { hidden: true }, el('h2', {}, 'Databases'),
    el('p', { class: 'hint' }, 'Built by the database runs of this study as they succeed.'),
    el('div', { class: 'table-scroll' }, databases.node));
  root.append(...historySections, databasesSection);

  let runsTable = null;
  const redraw = life.throttled(100, () => {
    const timed = runs.filter((r) => !isDatabase(r));
    for (const q of HISTORY_QUANTITIES) {
      plots.get(q.key).update(timed.map((r) => {
        const h = histories.entry(r.id);
        return { key: r.id, label: runLabel(r, multiEngine), colour: runColours.get(r.id),
          x: h.tau, y: h[q.key] };
      }));
    }
    window.rollsimPlots = { studyId, series: histories.exposed() };
  });
  const histories = new HistoryStore(life, redraw);

  // With more than one engine an Engine column, which stands for model.engine if it is varied.
  const columns = () => (multiEngine ? variables.filter((v) => v !== 'model.engine') : variables);
  const renderRuns = () => {
    if (!runsTable) {
      runsTable = table(['Run', ...(multiEngine ? ['Engine'] : []), ...columns().map(shortName),
        'State', 'Progress', 'ETA', 'φ [deg]', 'Outcome', 'Branch', 'φ_eq [deg]']);
      runsTable.node.classList.add('runs');
      runsBox.replaceChildren(runsTable.node);
    }
    updateRows(runsTable.tbody, runs, (r) => r.id, (r) => [
      el('a', { href: `#/runs/${r.id}` },
        el('span', { class: 'swatch', style: `background:${runColours.get(r.id)}` }), `#${r.id}`),
      ...(multiEngine ? [r.engine] : []),
      ...columns().map((v) => String(r.parameters[v] ?? '–')),
      stateBadge(r.state),
      progressCell(r),
      r.state === 'running' ? duration(r.eta_s) : '–',
      num(r.phi_deg, 2),
      r.outcome || '–',
      r.branch || '–',
      num(r.phi_eq_deg, 2),
    ]);
  };

  const refresh = guarded(life, async () => {
    const [{ data: study }, runItems, outcomeItems] = await Promise.all([
      api(`api/studies/${studyId}`, { signal: life.signal }),
      allItems(`api/studies/${studyId}/runs`, life.signal),
      allItems(`api/outcomes?study_id=${studyId}`, life.signal),
    ]);
    heading.textContent = `Study ${study.id}: ${study.name}`;
    description.textContent = study.description;
    summary.replaceChildren(summaryList([
      ['Method', study.method || '–'], ['Engine', study.engine], ['Created', when(study.created_at)],
      ['Runs', countsText(study.counts)],
      ['Progress', el('span', { class: 'progress-cell' },
        el('progress', { max: 100, value: Math.round(100 * study.progress) }),
        ` ${Math.round(100 * study.progress)} %`)],
      ['Spec hash', el('code', {}, study.spec_hash.slice(0, 16))],
    ]));
    variables = study.variables;
    runs = runItems;
    multiEngine = new Set(runs.map((r) => r.engine)).size > 1;
    runs.forEach((r, n) => runColours.set(r.id, colourOf(n)));
    updateRows(variablesTable.tbody, variables, (v) => v, (v) => [
      el('code', {}, v),
      [...new Set(runs.map((r) => JSON.stringify(r.parameters[v])))].join(', '),
      runs.length,
    ]);
    renderRuns();
    outcomes.update(outcomeItems.sort((a, b) => a.run_id - b.run_id || a.id - b.id));
    for (const r of runs) {
      if (!isDatabase(r) && !histories.runs.has(r.id) && r.state !== 'queued') {
        histories.fetch(r.id);
      }
    }
    redraw();
    for (const section of historySections) section.hidden = runs.every(isDatabase);
    databasesSection.hidden = !runs.some(isDatabase);
    if (!databasesSection.hidden) {
      const { data } = await api('api/databases', { signal: life.signal });
      databases.update(data.databases.filter((d) => d.study_id === studyId));
    }
  });
  const refreshSoon = life.throttled(300, refresh);

  life.events(`study_id=${studyId}`, (type, event) => {
    const run = runs.find((r) => r.id === event.run_id);
    if (type === 'run.progress' && run) {
      Object.assign(run, {
        step: event.data.step, tau: event.data.tau ?? run.tau, phi_deg: event.data.phi_deg,
        eta_s: event.data.eta_s,
        progress: run.steps_total > 0 ? Math.min(1, event.data.step / run.steps_total) : 1,
      });
      renderRuns();
      if (!isDatabase(run) && event.data.step > histories.entry(run.id).lastStep) {
        histories.fetch(run.id);
      }
      return;
    }
    if (type === 'run.started' && run && !isDatabase(run)) histories.reset(run.id);
    if (type !== 'run.checkpoint') refreshSoon();
  });
  refresh();
  life.every(POLL_MS, refresh);
}

// ---- #/runs/N -------------------------------------------------------------------------------

const BREAKDOWN = { key: 'breakdown', title: 'Vortex breakdown position', yLabel: 'x/c_r',
  spanGaps: false };

function runView(root, life, runId) {
  const heading = el('h1', {}, `Run ${runId}`);
  const back = el('p');
  const summary = el('div');
  const outcomes = outcomeTable(false);
  const { grid, plots } = plotGrid(life, [...HISTORY_QUANTITIES, BREAKDOWN]);
  const breakdownNote = el('figcaption', { class: 'hint' });
  grid.querySelector('[data-quantity=breakdown]').append(breakdownNote);
  const checkpoints = table(['Step', 'τ', 'Bytes', 'SHA-256', 'Written']);
  checkpoints.node.classList.add('checkpoints');
  const attempts = table(['Attempt', 'Worker', 'Slurm job', 'Started', 'Ended', 'Resumed from step',
    'Result', 'Error']);
  attempts.node.classList.add('attempts');
  const surfaceSelect = el('select', { id: 'snapshot-tau', disabled: true });
  const noSnapshots = 'No snapshots yet: the case writes them at output.snapshot_tau.';
  const surfaceHint = el('p', { class: 'hint' }, noSnapshots);
  const surfaceBox = el('div', { class: 'surface' });
  const surface = new SurfaceMap(surfaceBox);
  life.onEnd(() => surface.destroy());
  const pointPlots = plotGrid(life, [POINTS_CL_OF_PHI]);
  const points = pointsTable();
  const databaseLink = el('p');
  let run = null;
  let bands = [];
  let databaseId = null;

  const buttons = el('div', { class: 'actions' },
    actionButton('Cancel run', life, async () => {
      await api(`api/runs/${runId}/cancel`, { method: 'POST' });
      refresh();
    }),
    actionButton('Re-queue (dead runs)', life, async () => {
      await api(`api/runs/${runId}/requeue`, { method: 'POST' });
      refresh();
    }),
    actionButton('Re-classify', life, async () => {
      await api(`api/runs/${runId}/classify`, { method: 'POST' });
      refresh();
    }));
  // Shown for a time-accurate run; a database run has its points instead (known once the run is).
  const timedSections = [
    el('section', {}, el('h2', {}, 'Roll history'),
      el('p', { class: 'hint' }, 'Shaded: the classified equilibrium windows.'), grid),
    el('section', {}, el('h2', {}, 'Equilibrium outcomes'),
      el('div', { class: 'table-scroll' }, outcomes.node)),
    el('section', { class: 'surface-section' }, el('h2', {}, 'Upper-surface pressure'),
      el('div', { class: 'field' }, el('label', { for: 'snapshot-tau' }, 'Snapshot at τ'),
        surfaceSelect), surfaceHint, surfaceBox),
  ];
  const pointsSection = el('section', { class: 'points-section', hidden: true },
    el('h2', {}, 'Database points'),
    el('p', { class: 'hint' }, 'The steady solutions so far, one line per sweep and elevon ' +
      'deflection (down sweeps dashed), updated as the worker reports.'),
    databaseLink, pointPlots.grid, el('div', { class: 'table-scroll' }, points.node));
  root.append(heading, back, summary, buttons, pointsSection, ...timedSections,
    el('section', {}, el('h2', {}, 'Checkpoints'),
      el('div', { class: 'table-scroll' }, checkpoints.node)),
    el('section', {}, el('h2', {}, 'Attempts'), el('div', { class: 'table-scroll' }, attempts.node)));

  const redraw = life.throttled(100, () => {
    const h = histories.entry(runId);
    const label = run ? `#${runId} ${parameterText(run.parameters)}` : `#${runId}`;
    for (const q of HISTORY_QUANTITIES) {
      plots.get(q.key).update([{ key: runId, label, colour: colourOf(0), x: h.tau, y: h[q.key] }],
        bands);
    }
    plots.get('breakdown').update([
      { key: 'port', label: 'port', colour: colourOf(0), x: h.tau, y: h.port },
      { key: 'starboard', label: 'starboard', colour: colourOf(1), x: h.tau, y: h.starboard },
    ], bands);
    const overWing = h.port.some((x) => x !== null) || h.starboard.some((x) => x !== null);
    breakdownNote.textContent = h.tau.length > 0 && !overWing
      ? 'Neither vortex broke down over the wing (no position is stored then).' : '';
    window.rollsimPlots = { runId, series: histories.exposed() };
  });
  const histories = new HistoryStore(life, redraw);

  const pointsAsk = latest();
  const showPoints = life.throttled(300, guarded(life, async () => {
    const isLatest = pointsAsk();
    const { data } = await api(`api/runs/${runId}/points`, { signal: life.signal });
    if (!isLatest()) return;
    const series = pointSeries(data.points);
    pointPlots.plots.get('points').update(series);
    points.update(data.points);
    window.rollsimPoints = {
      runId, series: Object.fromEntries(series.map((s) => [s.label, { phi: s.x, Cl: s.y }])),
    };
  }));

  // The database is registered when its run succeeds.
  const showDatabaseLink = async () => {
    if (databaseId === null && run.state === 'succeeded') {
      const { data } = await api('api/databases', { signal: life.signal });
      databaseId = data.databases.find((d) => d.run_id === runId)?.id ?? null;
    }
    databaseLink.replaceChildren(databaseId === null
      ? el('span', { class: 'hint' }, 'Its database is registered when the run succeeds.')
      : el('a', { href: `#/databases/${databaseId}` }, `Its database: #${databaseId}`));
  };

  const showSurface = guarded(life, async () => {
    if (!surfaceSelect.value) return;
    const { data } = await api(`api/runs/${runId}/surface-cp?tau=${surfaceSelect.value}`,
      { signal: life.signal });
    const s = data.snapshot;
    surface.show(s);
    surfaceHint.textContent = `${s.file}: ${s.port.cp.length + s.starboard.cp.length} cells, ` +
      `C_p from ${num(s.cp_range[0])} to ${num(s.cp_range[1])}.`;
    window.rollsimSurface = {
      runId, tau: s.tau, points: s.points, cells: s.port.cp.length + s.starboard.cp.length,
      cpRange: s.cp_range,
    };
  });
  surfaceSelect.addEventListener('change', showSurface);

  const refreshSnapshots = async () => {
    const { data } = await api(`api/runs/${runId}/snapshots`, { signal: life.signal });
    const taus = data.snapshots.map((s) => String(s.tau));
    const known = [...surfaceSelect.options].map((o) => o.value);
    if (taus.join() === known.join()) return;
    const previous = surfaceSelect.value;
    surfaceSelect.replaceChildren(...taus.map((t) => el('option', { value: t }, t)));
    surfaceSelect.disabled = taus.length === 0;
    if (taus.length === 0) {
      surfaceHint.textContent = noSnapshots;
      return;
    }
    surfaceSelect.value = taus.includes(previous) ? previous : taus[taus.length - 1];
    if (surfaceSelect.value !== previous) showSurface();
  };

  const refresh = guarded(life, async () => {
    const [{ data }, { data: o }, { data: c }] = await Promise.all([
      api(`api/runs/${runId}`, { signal: life.signal }),
      api(`api/runs/${runId}/outcomes`, { signal: life.signal }),
      api(`api/runs/${runId}/checkpoints`, { signal: life.signal }),
    ]);
    run = data;
    heading.textContent = `Run ${run.id}: ${parameterText(run.parameters) || run.case.name}`;
    back.replaceChildren(el('a', { href: `#/studies/${run.study_id}` }, `← Study ${run.study_id}`));
    const tableFrom = run.case.model?.database;  // 0: none
    summary.replaceChildren(summaryList([
      ['State', stateBadge(run.state)], ['Engine', run.engine], ['Progress', progressCell(run)],
      ['Step', `${run.step} / ${run.steps_total}`],
      ['ETA', run.state === 'running' ? duration(run.eta_s) : '–'],
      ['φ [deg]', num(run.phi_deg, 2)], ['Outcome', run.outcome || '–'],
      ['Branch', run.branch || '–'], ['φ_eq [deg]', num(run.phi_eq_deg, 2)],
      ...(isDatabase(run) ? [] : [['Steps at inner max cycles', innerLimitText(
        run.steps_at_inner_max_cycles, run.step, run.case.time.inner_max_cycles)]]),
      ['Attempts spent', `${run.attempts} of ${run.max_attempts}`], ['Worker', run.worker || '–'],
      ['Case', `${run.case.name}, grid ${run.case.grid.preset}`],
      ...(tableFrom ? [['Table from', el('a', { href: `#/databases/${tableFrom}` },
        `database #${tableFrom}`)]] : []),
      ['Fingerprint', el('code', {}, run.fingerprint.slice(0, 16))],
      ...(run.error ? [['Error', el('span', { class: 'error-text' }, run.error)]] : []),
    ]));
    outcomes.update(o.outcomes.map((x) => ({ ...x, run_id: runId })));
    bands = o.outcomes.map((x) => ({ start: x.tau_start, end: x.tau_end, label: outcomeLabel(x),
      classification: x.classification, kind: x.kind }));
    updateRows(checkpoints.tbody, c.checkpoints, (x) => x.step, (x) => [
      x.step, num(x.tau, 2), x.bytes, el('code', { title: x.sha256 }, x.sha256.slice(0, 12)),
      when(x.created_at)]);
    updateRows(attempts.tbody, run.attempt_log, (a) => a.id, (a) => [
      a.id, a.worker, a.slurm_job_id ?? '–', when(a.started_at), when(a.ended_at),
      a.resumed_from_step ?? '–',
      stateBadge(a.result),
      a.error ? el('span', { class: 'error-text' }, a.error) : '–']);
    for (const section of timedSections) section.hidden = isDatabase(run);
    pointsSection.hidden = !isDatabase(run);
    if (isDatabase(run)) {
      showPoints();
      await showDatabaseLink();
      return;
    }
    if (run.state !== 'queued' && !histories.runs.has(runId)) histories.fetch(runId);
    await refreshSnapshots();
    redraw();
  });
  const refreshSoon = life.throttled(300, refresh);
  // Progress is frequent; the summary, outcomes and snapshots change slowly.
  const refreshLater = life.throttled(1000, refresh);

  life.events(`run_id=${runId}`, (type, event) => {
    // Until the run is known its events are taken for a time-accurate run's: a needless fetch of
    // an empty history at worst.
    const database = run !== null && isDatabase(run);
    if (type === 'run.progress') {
      if (database) showPoints();
      else if (event.data.step > histories.entry(runId).lastStep) histories.fetch(runId);
      refreshLater();
      return;
    }
    if (type === 'run.started' && !database) histories.reset(runId);
    refreshSoon();
  });
  refresh();
  life.every(POLL_MS, refresh);
}

// ---- #/databases and #/databases/N ----------------------------------------------------------

// A long sweep would flood the cell: its ends and count instead.
function anglesText(phi) {
  if (phi.length <= 7) return phi.map((p) => num(p, 1)).join(', ');
  return `${num(phi[0], 1)} … ${num(phi[phi.length - 1], 1)} (${phi.length} angles)`;
}

function databasesTable() {
  const t = table(['Database', 'Study', 'Run', 'α [deg]', 'Mach', 'C_lp [per rad]',
    'Roll angles φ [deg]', 'Created']);
  t.node.classList.add('databases');
  return {
    node: t.node,
    update(databases) {
      updateRows(t.tbody, databases.slice().reverse(), (d) => d.id, (d) => [
        el('a', { href: `#/databases/${d.id}` }, `#${d.id}`),
        el('a', { href: `#/studies/${d.study_id}` }, `#${d.study_id}`),
        el('a', { href: `#/runs/${d.run_id}` }, `#${d.run_id}`),
        num(d.alpha_deg, 2), num(d.mach, 3), sig(d.clp), anglesText(d.phi_deg), when(d.created_at),
      ]);
    },
  };
}

function pointsTable() {
  const t = table(['Item', 'Sweep', 'δ [deg]', 'φ [deg]', 'C_l', 'C_L', 'Cycles',
    'Residual drop [orders]', 'Converged', 'Breakdown port / starboard [x/c_r]']);
  t.node.classList.add('points');
  return {
    node: t.node,
    update(points) {
      updateRows(t.tbody, points, (p) => p.item, (p) => [
        p.item, p.sweep, num(p.delta_deg, 2), num(p.phi_deg, 2), sig(p.Cl), sig(p.CL),
        p.cycles, num(p.residual_drop_orders, 2),
        el('span', { class: p.converged ? null : 'not-converged' }, yesNo(p.converged)),
        `${num(p.breakdown_port_x)} / ${num(p.breakdown_starboard_x)}`,
      ]);
    },
  };
}

function databasesView(root, life) {
  const databases = databasesTable();
  const empty = el('p', { class: 'hint', hidden: true },
    'No databases yet: a study whose case has model.engine "database" builds one.');
  root.append(el('h1', {}, 'Databases'),
    el('p', { class: 'hint' }, 'The aerodynamic databases of the database runs: steady ' +
      'C_l(φ) and C_lδ(φ) up and down in roll angle, and the roll damping C_lp. A level-2 case ' +
      'uses one by its id in model.database.'),
    el('div', { class: 'table-scroll' }, databases.node), empty);
  const refresh = guarded(life, async () => {
    const { data } = await api('api/databases', { signal: life.signal });
    empty.hidden = data.databases.length > 0;
    databases.update(data.databases);
  });
  refresh();
  life.every(POLL_MS, refresh);
}

function dampingSummary(d) {
  const fit = d.free_decay_fit;
  return summaryList([
    ['C_lp [per rad]', sig(d.clp)],
    ['Forced oscillation: C_l0, C_lφ [per rad]', `${sig(d.cl0, 3)}, ${sig(d.cl_phi)}`],
    ['Forced-oscillation fit', `R² ${sig(d.r_squared)} over ${d.samples} steps`],
    ['Free-decay frequency it predicts', d.predicted_frequency === null ? 'none (no oscillation)'
      : `${num(d.predicted_frequency, 4)} rad per unit τ`],
    ['C_lp from the free decay [per rad]', fit ? sig(d.clp_free_decay) : 'not fitted'],
    ...(fit ? [
      ['Free-decay fit', `σ ${num(fit.damping, 4)} ± ${num(fit.damping_stderr, 4)} per unit τ, ` +
        `ω ${num(fit.frequency, 4)}, R² ${sig(fit.r_squared, 3)}`],
      ['Free decay / forced oscillation C_lp', num(d.clp_free_decay / d.clp, 2)],
    ] : []),
  ]);
}

function databaseView(root, life, databaseId) {
  const heading = el('h1', {}, `Database ${databaseId}`);
  const back = el('p', {}, el('a', { href: '#/databases' }, '← Databases'));
  const summary = el('div');
  const damping = el('div');
  const { grid, plots } = plotGrid(life, [CL_OF_PHI, CL_DELTA_OF_PHI]);
  const loops = table(['φ low [deg]', 'φ high [deg]', 'Largest |C_l up − C_l down|']);
  loops.node.classList.add('hysteresis');
  const loopsHint = el('p', { class: 'hint' });
  const deltaInput = el('input', { id: 'equilibria-delta', type: 'number', min: -10, max: 10,
    step: 'any', value: 0, required: true });
  const deltaForm = el('form', { class: 'inline-form' },
    el('label', { for: 'equilibria-delta' }, 'Elevon deflection δ [deg]'), deltaInput,
    el('button', { type: 'submit' }, 'Find the equilibria'));
  const equilibria = table(['Branch', 'φ [deg]', 'dC_l/dφ [per rad]', 'Stable', 'Branch only']);
  equilibria.node.classList.add('equilibria');
  const equilibriaHint = el('p', { class: 'hint', 'aria-live': 'polite' });
  const points = pointsTable();
  // For tests and the console.
  const exposed = { id: databaseId, cl: null, points: [], equilibria: null };
  window.rollsimDatabase = exposed;
  root.append(heading, back, summary,
    el('section', {}, el('h2', {}, 'Roll damping'), damping),
    el('section', { class: 'coefficients-section' }, el('h2', {}, 'Static coefficients'),
      el('p', { class: 'hint' }, 'The level-2 table: the up sweep solid, the down sweep dashed; ' +
        'shaded, the hysteresis loops, where the sweeps differ.'),
      grid, el('div', { class: 'table-scroll' }, loops.node), loopsHint),
    el('section', {}, el('h2', {}, 'Static equilibria'),
      el('p', { class: 'hint' }, 'The zeros of C_l(φ) + C_lδ(φ) δ on each sweep and on the ' +
        'outward branch (the up sweep for φ ≥ 0, the down sweep below: what the level-2 model ' +
        'without memory reads). Stable: a restoring slope; a jump of the outward branch has ' +
        'none. Branch only: inside a hysteresis loop, where the other sweep lacks it.'),
      deltaForm, el('div', { class: 'table-scroll' }, equilibria.node), equilibriaHint),
    el('section', {}, el('h2', {}, 'Steady points'),
      el('div', { class: 'table-scroll' }, points.node)));

  const equilibriaAsk = latest();
  const showEquilibria = guarded(life, async () => {
    if (!deltaInput.reportValidity()) return;
    const isLatest = equilibriaAsk();
    const { data } = await api(`api/databases/${databaseId}/equilibria?delta_deg=` +
      `${encodeURIComponent(deltaInput.value)}`, { signal: life.signal });
    if (!isLatest()) return;
    updateRows(equilibria.tbody, data.equilibria, (e) => `${e.branch} ${e.phi_deg}`, (e) => [
      e.branch, num(e.phi_deg, 2),
      e.slope_per_rad === null ? 'jump' : sig(e.slope_per_rad, 3),
      yesNo(e.stable), yesNo(e.branch_only),
    ]);
    equilibriaHint.textContent = data.equilibria.length === 0
      ? `No equilibrium in the table's range at δ = ${num(data.delta_deg, 2)}°: the rolling ` +
        'moment keeps one sign.'
      : `${data.equilibria.length} equilibria at δ = ${num(data.delta_deg, 2)}°.`;
    exposed.equilibria = data;
  });
  deltaForm.addEventListener('submit', (e) => {
    e.preventDefault();
    showEquilibria();
  });
  deltaInput.addEventListener('change', showEquilibria);

  // A database never changes once registered: one fetch.
  guarded(life, async () => {
    const { data: db } = await api(`api/databases/${databaseId}`, { signal: life.signal });
    heading.textContent = `Database ${db.id}: α ${num(db.alpha_deg, 2)}°, Mach ${num(db.mach, 3)}`;
    back.append(' · ', el('a', { href: `#/studies/${db.study_id}` }, `Study ${db.study_id}`),
      ' · ', el('a', { href: `#/runs/${db.run_id}` }, `Run ${db.run_id}`));
    const deltas = [...new Set(db.points.map((p) => p.delta_deg))];
    summary.replaceChildren(summaryList([
      ['Roll angles φ [deg]', anglesText(db.phi_deg)],
      ['Elevon deflections δ [deg]', deltas.map((d) => num(d, 2)).join(', ')],
      ['Steady points', `${db.points.length}, ${db.points.filter((p) => p.converged).length} ` +
        'converged'],
      ['Created', when(db.created_at)],
      ['File', el('code', {}, db.path)],
      ['SHA-256', el('code', { title: db.sha256 }, db.sha256.slice(0, 16))],
    ]));
    damping.replaceChildren(dampingSummary(db.damping));
    const bands = hysteresisBands(db.hysteresis, db.table.phi_deg);
    const cl = tableSeries(db.table, 'cl');
    plots.get('Cl').update(cl, bands);
    plots.get('cl_delta').update(tableSeries(db.table, 'cl_delta'), bands);
    updateRows(loops.tbody, db.hysteresis, (h) => `${h.phi_low_deg} ${h.phi_high_deg}`, (h) => [
      h.phi_low_deg === null ? 'open' : num(h.phi_low_deg, 2),
      h.phi_high_deg === null ? 'open' : num(h.phi_high_deg, 2),
      sig(h.max_cl_difference, 3),
    ]);
    loops.node.hidden = db.hysteresis.length === 0;
    loopsHint.textContent = db.hysteresis.length === 0
      ? `No hysteresis loop: the sweeps agree to within ${db.hysteresis_tolerance} in C_l at ` +
        'every roll angle.'
      : `Loops: where the sweeps differ by more than ${db.hysteresis_tolerance} in C_l; open: ` +
        'the loop runs past the end of the table.';
    points.update(db.points);
    exposed.points = db.points;
    exposed.cl = Object.fromEntries(cl.map((s) => [s.key, { phi: s.x, cl: s.y }]));
    await showEquilibria();
  })();
}

// ---- routing ------------------------------------------------------------------------------

const ROUTES = [
  [/^#?\/?$/, studiesView],
  [/^#\/studies$/, studiesView],
  [/^#\/submit$/, submitView],
  [/^#\/studies\/(\d+)$/, (root, life, id) => studyView(root, life, Number(id))],
  [/^#\/runs\/(\d+)$/, (root, life, id) => runView(root, life, Number(id))],
  [/^#\/databases$/, databasesView],
  [/^#\/databases\/(\d+)$/, (root, life, id) => databaseView(root, life, Number(id))],
];

let current = null;

function route() {
  if (current) current.end();
  current = new Lifetime();
  const root = document.getElementById('view');
  root.replaceChildren();
  setStatus(flash);
  flash = '';
  for (const [pattern, view] of ROUTES) {
    const match = pattern.exec(location.hash);
    if (match) {
      view(root, current, ...match.slice(1));
      return;
    }
  }
  root.append(el('h1', {}, 'Not found'), el('p', {}, el('a', { href: '#/' }, 'The studies')));
}

window.addEventListener('hashchange', route);
route();
