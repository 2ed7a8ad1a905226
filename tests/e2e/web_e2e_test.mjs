// SPDX-License-Identifier: MIT
// The page end to end, as a person uses it: Debian's chromium, driven by playwright-core,
// against a real rollsim-server with two workers and a scratch SQLite file on a loopback port.
// A refused submission shows the error path at the offending value; a tiny study submitted
// through the page (double-clicked, queued once) runs while the page follows it live; the plots
// hold every run's history; the run page shows its outcomes, checkpoints, attempts and the
// surface C_p map. A database study on the tiny grid builds an aerodynamic database: its run's
// page plots the steady points as they come, the database's page its C_l(phi) sweeps, damping,
// points and the static equilibria at a chosen deflection; a study of the level-2 engines over
// that database reads as a comparison of engines. Screenshots go to SCRATCH, and to docs/ when
// ROLLSIM_SAVE_DOCS=1.
//
// Usage: node web_e2e_test.mjs ROLLSIM_SERVER ROLLSIM_WORKER SCRATCH_DIR

import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import readline from 'node:readline';
import test from 'node:test';
import { fileURLToPath } from 'node:url';

const [SERVER, WORKER, SCRATCH] = process.argv.slice(2);
const REPO = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const SAVE_DOCS = process.env.ROLLSIM_SAVE_DOCS === '1';
const STEP_TIMEOUT = 120_000;

let chromium;
try {
  ({ chromium } = await import('playwright-core'));
} catch {
  console.error('web_e2e_test: playwright-core is missing: run `npm ci --prefix tests/e2e`');
  process.exit(1);
}

// The tiny grid at 0.5 tau per step, about 20 ms a step on one thread: 80 steps, a snapshot at
// tau 10, checkpoints every 10 steps (tests/server/service_e2e_test.py's case).
function tinyStudy(points) {
  return {
    name: 'web tiny vis4',
    description: 'The page end-to-end test: vis4 on the tiny grid.',
    case: {
      name: 'tiny',
      grid: { preset: 'tiny' },
      steady: { max_cycles: 40 },
      time: { dtau: 0.5, tau_end: 40, inner_max_cycles: 4 },
      schedule: {
        preset: 'custom',
        segments: [
          { type: 'ramp', tau_start: 0, tau_end: 3, delta_start_deg: 0, delta_end_deg: 5 },
          { type: 'hold', tau_start: 3, tau_end: 1000, delta_start_deg: 5 },
        ],
      },
      output: { checkpoint_every: 10, snapshot_tau: [10] },
    },
    method: {
      type: 'list',
      variables: [{ path: 'numerics.dissipation.vis4' }],
      list_of_points: points.map((p) => [p]),
    },
  };
}
const STEPS = 80;

// Steady sweeps at phi -10, 0, 10 up and down at delta 0 and 5, then the damping runs: 12 points
// and 13 items, about 4 s with one worker.
const DATABASE_STUDY = {
  name: 'web database',
  description: 'The page end-to-end test: tiny sweeps.',
  case: {
    name: 'tiny database',
    grid: { preset: 'tiny' },
    steady: { max_cycles: 60, residual_drop: 3.0 },
    time: { dtau: 0.5, inner_max_cycles: 4 },
    model: { engine: 'database' },
    database: {
      phi_min_deg: -10, phi_max_deg: 10, phi_step_deg: 10, delta_deg: [0, 5],
      damping_amplitude_deg: 4, damping_reduced_frequency: 0.4, damping_periods: 2,
    },
    output: { progress_every: 10 },
  },
};
const DATABASE_POINTS = 12;

// The two level-2 engines over database `id`, under tinyStudy's schedule: milliseconds a run.
function enginesStudy(id) {
  const tiny = tinyStudy([]).case;
  return {
    name: 'web models',
    description: 'The page end-to-end test: level 2 with and without hysteresis.',
    case: {
      name: 'tiny models', grid: tiny.grid, time: { dtau: 0.5, tau_end: 40 },
      schedule: tiny.schedule, model: { engine: 'level2', database: id },
    },
    method: {
      type: 'list',
      variables: [{ path: 'model.engine', values: ['level2', 'level2-hysteresis'] }],
      list_of_points: [['level2'], ['level2-hysteresis']],
    },
  };
}

// rollsim-server on a port of its choosing, with short leases like the service tests.
async function startServer(home) {
  const log = fs.createWriteStream(path.join(home, 'server.log'));
  const child = spawn(SERVER, [
    '--db', path.join(home, 'study.sqlite'), '--data', path.join(home, 'data'),
    '--port', '0', '--workers', '2', '--worker-binary', WORKER, '--lease', '3',
    '--worker-arg=--heartbeat=0.5', '--worker-arg=--poll=0.2', '--worker-arg=--report-every=0.2',
    '--web', path.join(REPO, 'web'), '--studies', path.join(REPO, 'studies'),
  ], { env: { ...process.env, OMP_NUM_THREADS: '1' }, stdio: ['ignore', 'pipe', 'pipe'] });
  const errors = [];
  child.stderr.on('data', (chunk) => errors.push(chunk));
  child.stderr.pipe(log);
  const url = await new Promise((resolve, reject) => {
    const fail = (why) => {
      clearTimeout(timer);
      reject(new Error(`${why}: ${Buffer.concat(errors).toString().trim()}`));
    };
    const timer = setTimeout(() => fail('the server did not say where it listens'), 30_000);
    child.on('error', (e) => fail(`the server did not start (${e.message})`));
    child.on('exit', (code) => fail(`the server exited (${code})`));
    readline.createInterface({ input: child.stdout }).on('line', (line) => {
      log.write(`${line}\n`);
      const match = /listening on (http:\/\/127\.0\.0\.1:\d+)\//.exec(line);
      if (match) {
        clearTimeout(timer);
        resolve(match[1]);
      }
    });
  });
  return { child, url };
}

async function stopServer(child) {
  if (child.exitCode !== null) return;
  const exited = new Promise((resolve) => child.on('exit', resolve));
  child.kill('SIGTERM');
  await exited;
}

async function getJson(url) {
  const response = await fetch(url);
  assert.equal(response.status, 200, `GET ${url}`);
  return response.json();
}

async function postStudy(url, study) {
  const response = await fetch(`${url}/api/studies`, {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(study),
  });
  assert.equal(response.status, 202, `POST a study: ${await response.clone().text()}`);
  return response.json();
}

// docs: false for a picture that is only worth a look in SCRATCH, or that docs/ holds from
// elsewhere (the README's study page is the demo's, not this tiny one).
function saveShot(buffer, name, { docs = true } = {}) {
  fs.writeFileSync(path.join(SCRATCH, name), buffer);
  if (SAVE_DOCS && docs) fs.writeFileSync(path.join(REPO, 'docs', name), buffer);
}

test('the page over a real server', { timeout: 600_000 }, async (t) => {
  assert.ok(SERVER && WORKER && SCRATCH, 'usage: web_e2e_test.mjs SERVER WORKER SCRATCH');
  fs.rmSync(SCRATCH, { recursive: true, force: true });
  fs.mkdirSync(SCRATCH, { recursive: true });
  const server = await startServer(SCRATCH);
  const browser = await chromium.launch({
    executablePath: '/usr/bin/chromium', args: ['--headless', '--no-sandbox'],
  });
  t.after(async () => {
    await browser.close();
    await stopServer(server.child);
  });
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  page.setDefaultTimeout(STEP_TIMEOUT);

  // Nothing may leave the machine: every request is to the server under test.
  const foreign = [];
  const submissions = [];
  await page.route('**/*', (route) => {
    const url = new URL(route.request().url());
    if (url.origin === server.url) return route.continue();
    foreign.push(url.href);
    return route.abort();
  });
  page.on('request', (r) => {
    if (r.method() === 'POST' && new URL(r.url()).pathname === '/api/studies') {
      submissions.push(r.headers()['idempotency-key']);
    }
  });
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));

  await t.test('a bundled study fills the editor', async () => {
    await page.goto(`${server.url}/#/submit`);
    await page.waitForFunction(() => document.querySelectorAll('#bundled option').length > 1);
    await page.selectOption('#bundled', { index: 1 });
    const text = await page.inputValue('#study-text');
    assert.ok(JSON.parse(text).method, 'the bundled document has a method');
  });

  await t.test('an invalid value is refused and shown at its field', async () => {
    await page.fill('#study-text', JSON.stringify(tinyStudy([2.0, -1.0]), null, 2));
    await page.click('.submit-form button[type=submit]');
    const paths = page.locator('#study-errors .error-path');
    await paths.first().waitFor();
    assert.ok((await paths.allTextContents()).includes('method.list_of_points[1][0]'));
    const marked = page.locator('#study-errors mark.error-value');
    assert.equal(await marked.count(), 1);
    assert.equal((await marked.textContent()).trim(), '-1');
    const note = await page.locator('#study-errors .error-note').textContent();
    assert.match(note, /method\.list_of_points\[1\]\[0\]/);
    // The path's button puts the cursor on the value.
    await page.locator('#study-errors .error-path').first().press('Enter');
    const selected = await page.$eval('#study-text',
      (a) => a.value.slice(a.selectionStart, a.selectionEnd));
    assert.equal(selected, '-1');
    assert.equal((await getJson(`${server.url}/api/studies`)).items.length, 0,
      'a refused study queued nothing');
  });

  await t.test('a double-clicked submission queues one study', async () => {
    await page.fill('#study-text', JSON.stringify(tinyStudy([2.0, 1.75]), null, 2));
    await page.dblclick('.submit-form button[type=submit]');
    await page.waitForFunction(() => location.hash === '#/studies/1');
    assert.ok(submissions.length >= 2, 'the invalid and the valid submission were sent');
    const valid = submissions.slice(1);
    assert.ok(valid.every((key) => key && key === valid[0]), `one key: ${submissions}`);
    assert.notEqual(submissions[0], valid[0], 'an edited text is a new submission');
    assert.equal((await getJson(`${server.url}/api/studies`)).items.length, 1);
  });

  await t.test('the study page follows its runs live', async () => {
    const rows = page.locator('table.runs tbody tr');
    await page.waitForFunction(() => document.querySelectorAll('table.runs tbody tr').length === 2);
    await page.locator('table.runs [data-state=running]').first().waitFor();
    await page.waitForFunction(() => [...document.querySelectorAll('table.runs [data-state]')]
      .map((s) => s.dataset.state).join() === 'succeeded,succeeded');
    assert.equal(await rows.count(), 2);
    await page.waitForFunction((steps) => {
      const p = window.rollsimPlots;
      const series = p && p.studyId === 1 ? Object.values(p.series) : [];
      return series.length === 2 && series.every((s) => s.tau.length === steps + 1);
    }, STEPS);
    const plots = await page.evaluate(() => window.rollsimPlots);
    for (const [id, s] of Object.entries(plots.series)) {
      for (const key of ['phi', 'dphi', 'Cl', 'delta']) {
        assert.equal(s[key].length, s.tau.length, `run ${id}: ${key} has a value per tau`);
      }
      assert.ok(s.phi.some((v) => v !== 0), `run ${id}: the roll angle moves`);
    }
    assert.equal(await page.locator('.plots .uplot').count(), 4);
    const legend = await page.locator('.plots .uplot').first().textContent();
    assert.match(legend, /vis4=2/);
    assert.match(legend, /vis4=1\.75/);
    await page.locator('table.outcomes tbody tr').first().waitFor();
    saveShot(await page.screenshot({ fullPage: true }), 'web_study_page.png', { docs: false });
  });

  await t.test('the run page: outcomes, checkpoints, attempts, equilibrium windows', async () => {
    await page.focus('table.runs a[href="#/runs/1"]');
    await page.keyboard.press('Enter');
    await page.waitForFunction(() => location.hash === '#/runs/1');
    await page.locator('table.outcomes tbody tr').first().waitFor();
    const kinds = await page.locator('table.outcomes tbody tr td:first-child').allTextContents();
    assert.ok(kinds.includes('end'), `outcome kinds ${kinds}`);
    await page.locator('table.attempts [data-state=succeeded]').waitFor();
    const steps = await page.locator('table.checkpoints tbody td:first-child').allTextContents();
    assert.deepEqual(steps, [String(STEPS), String(STEPS - 10)], 'two checkpoint generations');
    await page.waitForFunction((steps) => {
      const p = window.rollsimPlots;
      return p && p.runId === 1 && p.series[1] && p.series[1].tau.length === steps + 1;
    }, STEPS);
    assert.equal(await page.locator('.plots .uplot').count(), 5, 'four histories and breakdown');
    // The steps that ran out of inner cycles, as the stored history counts them.
    const run = await getJson(`${server.url}/api/runs/1`);
    const { rows } = await getJson(`${server.url}/api/runs/1/history`);
    const limit = run.case.time.inner_max_cycles;
    const atLimit = rows.filter((r) => r.step > 0 && r.inner_cycles >= limit).length;
    assert.equal(run.steps_at_inner_max_cycles, atLimit);
    assert.match(await page.locator('.summary').first().textContent(),
      new RegExp(`Steps at inner max cycles\\s*${atLimit} of ${STEPS} \\(at ${limit} cycles\\)`));
  });

  await t.test('the surface C_p map', async () => {
    await page.waitForFunction(() => window.rollsimSurface && window.rollsimSurface.runId === 1);
    const surface = await page.evaluate(() => window.rollsimSurface);
    assert.equal(surface.tau, 10);
    assert.ok(surface.points.length > 0 && surface.cells > 0, 'points and cells');
    assert.ok(surface.points.some(([, y]) => y < 0) && surface.points.some(([, y]) => y > 0),
      'port and starboard');
    assert.ok(surface.cpRange[0] < surface.cpRange[1]);
    const coloured = await page.$eval('.surface-canvas', (canvas) => {
      const data = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
      let n = 0;
      for (let i = 0; i < data.length; i += 4) {
        if (Math.max(data[i], data[i + 1], data[i + 2]) - Math.min(data[i], data[i + 1],
          data[i + 2]) > 60) n++;
      }
      return n / (canvas.width * canvas.height);
    });
    assert.ok(coloured > 0.1, `the map is drawn (${coloured} of the canvas coloured)`);
    const section = page.locator('.surface-section');
    await section.scrollIntoViewIfNeeded();
    saveShot(await section.screenshot(), 'web_surface_map.png');
  });

  let database = null;
  await t.test('a database run\'s page plots its points as the worker reports them', async () => {
    const study = await postStudy(server.url, DATABASE_STUDY);
    const [run] = (await getJson(`${server.url}/api/studies/${study.id}/runs`)).items;
    assert.equal(run.engine, 'database');
    // Opened while the run is queued or running: its points arrive through the page's updates.
    await page.goto(`${server.url}/#/runs/${run.id}`);
    await page.locator('.points-section').waitFor();
    await page.locator('.summary [data-state=succeeded]').waitFor();
    await page.waitForFunction(({ id, n }) => {
      const p = window.rollsimPoints;
      const series = p && p.runId === id ? Object.values(p.series) : [];
      return series.reduce((sum, s) => sum + s.phi.length, 0) === n;
    }, { id: run.id, n: DATABASE_POINTS });
    const { series } = await page.evaluate(() => window.rollsimPoints);
    assert.deepEqual(Object.keys(series).sort(), ['down δ=0°', 'down δ=5°', 'up δ=0°', 'up δ=5°']);
    for (const [label, s] of Object.entries(series)) {
      assert.deepEqual(s.phi, [-10, 0, 10], `${label}: ascending in phi`);
    }
    assert.equal(await page.locator('table.points tbody tr').count(), DATABASE_POINTS);
    assert.equal(await page.locator('.points-section .uplot').count(), 1);
    assert.ok(!(await page.locator('[data-quantity=phi]').isVisible()), 'no roll history');
    [database] = (await getJson(`${server.url}/api/databases`)).databases
      .filter((d) => d.run_id === run.id);
    assert.ok(database, 'the run registered its database');
    await page.locator(`.points-section a[href="#/databases/${database.id}"]`).waitFor();
    saveShot(await page.screenshot({ fullPage: true }), 'web_database_run_page.png',
      { docs: false });
  });

  await t.test('the databases and a database\'s sweeps, damping and equilibria', async () => {
    await page.click('nav a[href="#/databases"]');
    const row = page.locator(`table.databases tr[data-key="${database.id}"]`);
    await row.waitFor();
    assert.equal(await row.locator(`a[href="#/runs/${database.run_id}"]`).count(), 1);
    assert.match(await row.textContent(), /-10, 0, 10/);
    await row.locator(`a[href="#/databases/${database.id}"]`).click();
    await page.waitForFunction((id) => window.rollsimDatabase?.id === id
      && window.rollsimDatabase.equilibria !== null, database.id);
    const shown = await page.evaluate(() => window.rollsimDatabase);
    for (const sweep of ['up', 'down']) {
      assert.deepEqual(shown.cl[sweep].phi, [-10, 0, 10], `${sweep}: three points, ascending`);
      assert.equal(shown.cl[sweep].cl.length, 3);
    }
    const clPlot = page.locator('[data-quantity=Cl] .uplot');
    assert.equal(await clPlot.locator('.u-legend .u-series').count(), 3, 'phi, up and down');
    assert.match(await clPlot.textContent(), /up sweep.*down sweep/s);
    assert.equal(await page.locator('table.points tbody tr').count(), DATABASE_POINTS);
    assert.match(await page.locator('.summary').nth(1).textContent(), /C_lp from the free decay/);

    // The equilibria follow the deflection typed in, as the API computes them.
    const check = async (delta) => {
      const expected = await getJson(
        `${server.url}/api/databases/${database.id}/equilibria?delta_deg=${delta}`);
      const got = await page.$$eval('table.equilibria tbody tr',
        (trs) => trs.map((tr) => [...tr.cells].map((td) => td.textContent)));
      assert.equal(got.length, expected.equilibria.length, `δ ${delta}: ${JSON.stringify(got)}`);
      expected.equilibria.forEach((e, n) => {
        assert.equal(got[n][0], e.branch);
        assert.ok(Math.abs(Number(got[n][1]) - e.phi_deg) < 0.006, `${got[n][1]} ~ ${e.phi_deg}`);
        assert.equal(got[n][3], e.stable ? 'yes' : 'no');
      });
      return expected;
    };
    assert.equal((await check(0)).delta_deg, 0);
    await page.fill('#equilibria-delta', '1');
    await page.press('#equilibria-delta', 'Enter');
    await page.waitForFunction(() => window.rollsimDatabase.equilibria.delta_deg === 1);
    const moved = await check(1);
    assert.ok(moved.equilibria.some((e) => e.phi_deg > 1), 'δ = 1° trims the wing off 0');
    await page.locator('#equilibria-delta').blur();  // no focus ring in the picture
    saveShot(await page.screenshot({ fullPage: true }), 'web_database_page.png');
  });

  await t.test('a study of two engines over the database', async () => {
    const study = await postStudy(server.url, enginesStudy(database.id));
    await page.goto(`${server.url}/#/studies/${study.id}`);
    await page.waitForFunction(() => [...document.querySelectorAll('table.runs [data-state]')]
      .map((s) => s.dataset.state).join() === 'succeeded,succeeded');
    const headers = await page.locator('table.runs thead th').allTextContents();
    assert.equal(headers.filter((h) => /engine/i.test(h)).join(), 'Engine', `${headers}`);
    const engines = await page.locator('table.runs tbody td:nth-child(2)').allTextContents();
    assert.deepEqual(engines, ['level2', 'level2-hysteresis']);
    assert.match(await page.locator('.summary').textContent(), /level2, level2-hysteresis/);
    await page.waitForFunction(({ id, steps }) => {
      const p = window.rollsimPlots;
      const series = p && p.studyId === id ? Object.values(p.series) : [];
      return series.length === 2 && series.every((s) => s.tau.length === steps + 1);
    }, { id: study.id, steps: STEPS });
    const labels = await page.locator('[data-quantity=phi] .u-legend .u-label').allTextContents();
    assert.equal(labels.length, 3, `τ and two runs: ${labels}`);
    assert.match(labels[1], /^#\d+ engine=level2$/);
    assert.match(labels[2], /^#\d+ engine=level2-hysteresis$/);
    saveShot(await page.screenshot({ fullPage: true }), 'web_engines_study_page.png',
      { docs: false });
  });

  await t.test('a narrow window stacks the plots', async () => {
    await page.setViewportSize({ width: 600, height: 900 });
    const columns = await page.$eval('.plots', (p) => getComputedStyle(p).gridTemplateColumns);
    assert.equal(columns.split(' ').length, 1, `one column: ${columns}`);
    // The plots follow the new width through a resize observer, a frame or more later: wait for
    // the layout to settle (a loaded machine once measured it at 616 px), then check it.
    await page.waitForFunction(() => document.documentElement.scrollWidth <= 600, null,
      { timeout: 5000 }).catch(() => {});  // the assertion below reports the width
    const width = await page.evaluate(() => document.documentElement.scrollWidth);
    assert.ok(width <= 600, `no sideways scrolling (${width} px)`);
  });

  await t.test('no request left the machine and the page raised nothing', () => {
    assert.deepEqual(foreign, []);
    assert.deepEqual(pageErrors, []);
  });
});
