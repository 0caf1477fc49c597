// Site reports: the form (#/report) — a site with its map preview, compositions as
// checkboxes, layouts, victims, deadline and level — which launches POST /api/reports, and
// one report (#/reports/{id}), drawn from GET /api/reports/{id}: the verdict sentence first
// (`data-verdict`), the ranked table (the recommended row `data-cheapest`), the deadline
// chart (each composition's rescue curve with a line at the deadline) and the site's
// picture (its first layout, from GET /api/reports/{id}/site). It refreshes until done.
// The form records no replays unless asked (`frame_rate_hz: 0`; the table is the same).

import { el, fmtPct, fmtS, fmtTime, shortId } from '../util.js';
import { ArenaView } from '../arena.js';
import { teamColor, teamLabel } from '../teams.js';
import { ApiError, get, getScenario, listScenarios, post } from '../api.js';
import { deadlineChart, setChartWidth } from '../charts.js';
import { plainMessage } from '../words.js';

const REFRESH_MS = 2000;

/** The compositions offered, the service's default five checked. */
const COMPOSITIONS = [
  ['explorer_ugv', true],
  ['explorer_2ugv', true],
  ['slam_ugv', false],
  ['uav_ugv', true],
  ['2uav_1ugv', true],
  ['1uav_2ugv', false],
  ['2uav_2ugv', true],
];

function field(label, input, name) {
  return el('label', { class: 'field' }, el('span', {}, label), input, el('div', { class: 'field-error', id: `err-${name}`, role: 'alert' }));
}

// ---- the form ----

function mountForm(root, isCurrent) {
  const scenarioSel = el('select', { name: 'scenario', id: 'r-scenario' });
  const compBoxes = COMPOSITIONS.map(([t, on]) => el('input', { type: 'checkbox', name: 'compositions', value: t, id: `r-comp-${t}`, checked: on }));
  const layoutsIn = el('input', { type: 'number', name: 'layouts', id: 'r-layouts', min: 1, max: 1000, value: 20 });
  const victimsIn = el('input', { type: 'number', name: 'victims', id: 'r-victims', min: 1, max: 100, placeholder: 'the site’s' });
  const limitIn = el('input', { type: 'number', name: 'time_limit_s', id: 'r-limit', min: 1, step: 'any', value: 600 });
  const deadlineIn = el('input', { type: 'number', name: 'deadline_s', id: 'r-deadline', min: 1, step: 'any', placeholder: 'the time limit' });
  const levelIn = el('input', { type: 'number', name: 'level', id: 'r-level', min: 1, max: 99, step: 'any', value: 90 });
  // A report is read as its table: its missions record no frames unless asked (a large
  // site's replays would not fit the recording budget).
  const recordIn = el('input', { type: 'checkbox', name: 'record', id: 'r-record' });
  const formError = el('p', { class: 'field-error', id: 'err-form', role: 'alert' });
  const submit = el('button', { type: 'submit', id: 'r-submit' }, 'Launch report');
  const form = el(
    'form',
    { class: 'panel stack', id: 'report-form', novalidate: true },
    el('h2', {}, 'Site report'),
    el('p', { class: 'small muted' }, 'Which team to send? Every composition runs every victim layout with the same seeds; they are ranked by their chance of reaching everyone within the deadline.'),
    field('Site', scenarioSel, 'scenario'),
    el('fieldset', { class: 'field' }, el('legend', {}, 'Compositions'),
      ...COMPOSITIONS.map(([t], i) => el('label', { class: 'check', for: `r-comp-${t}` }, compBoxes[i], teamLabel(t))),
      el('div', { class: 'field-error', id: 'err-compositions', role: 'alert' })),
    field('Victim layouts', layoutsIn, 'layouts'),
    field('Victims per layout', victimsIn, 'victims'),
    field('Time limit, s', limitIn, 'time_limit_s'),
    field('Deadline, s', deadlineIn, 'deadline_s'),
    field('Level, %', levelIn, 'level'),
    el('label', { class: 'check', for: 'r-record' }, recordIn, 'record replays (at the server’s frame rate)'),
    el('div', { class: 'field-error', id: 'err-frame_rate_hz', role: 'alert' }),
    el('div', { class: 'submit-bar' }, formError, submit),
  );
  const previewCanvas = el('canvas', { class: 'arena', role: 'img', 'aria-label': 'Map preview of the selected site' });
  const previewInfo = el('div', { class: 'muted small' });
  const preview = el('section', { class: 'panel', id: 'map-preview' }, el('h2', {}, 'Map preview'), el('div', { class: 'canvas-wrap' }, previewCanvas), previewInfo);
  const recent = el('section', { class: 'panel', id: 'report-list' });
  root.append(el('div', { class: 'launch' }, form, preview), recent);
  const view = new ArenaView(previewCanvas, { maxHeightPx: 420 });

  async function showPreview() {
    const name = scenarioSel.value;
    if (!name) return;
    try {
      const s = await getScenario(name);
      if (!isCurrent() || scenarioSel.value !== name) return;
      view.setScenario(s);
      preview.dataset.shows = name;
      previewInfo.textContent = `${name}: ${s.arena.size[0]} × ${s.arena.size[1]} m, ${s.victims.length} victims`;
    } catch (e) {
      previewInfo.textContent = `Could not load ${name}: ${e.message}`;
    }
  }
  scenarioSel.addEventListener('change', showPreview);
  listScenarios().then((list) => {
    if (!isCurrent()) return;
    scenarioSel.replaceChildren(...list.map((s) => el('option', { value: s.name }, s.name)));
    showPreview();
  }).catch((e) => { previewInfo.textContent = `Could not list the sites: ${e.message}`; });
  get('/api/reports').then((list) => {
    if (!isCurrent()) return;
    const items = list.items || [];
    recent.replaceChildren(el('h2', {}, 'Reports'), items.length
      ? el('ul', {}, items.slice(0, 20).map((r) => el('li', {}, el('a', { href: `#/reports/${r.id}` }, `report ${shortId(r.id)}`), ` · ${fmtTime(r.created_at)} · ${fmtPct(r.progress)} done`)))
      : el('p', { class: 'muted small' }, 'No report yet.'));
  }).catch(() => {});

  function body() {
    const num = (input) => (input.value.trim() === '' ? null : Number(input.value));
    const b = {
      scenario: scenarioSel.value,
      compositions: compBoxes.filter((c) => c.checked).map((c) => c.value),
      layouts: { count: num(layoutsIn) },
      time_limit_s: num(limitIn),
    };
    const v = num(victimsIn);
    if (v !== null) b.layouts.victims = [v, v];
    if (num(deadlineIn) !== null) b.deadline_s = num(deadlineIn);
    if (num(levelIn) !== null) b.level = num(levelIn) / 100;
    if (!recordIn.checked) b.frame_rate_hz = 0;
    return b;
  }

  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    formError.textContent = '';
    for (const e of form.querySelectorAll('.field-error')) e.textContent = '';
    submit.disabled = true;
    try {
      const r = await post('/api/reports', body());
      location.hash = `#/reports/${r.id}`;
    } catch (err) {
      const f = err instanceof ApiError ? String(err.field || '') : '';
      const name = f.replace(/[.[].*$/, '');
      const slot = name && form.querySelector(`#err-${name}`);
      if (slot) slot.textContent = plainMessage(err.message, name);
      else formError.textContent = f ? plainMessage(err.message, `The field ${f}`) : err.message;
    } finally {
      submit.disabled = false;
    }
  });
}

// ---- one report ----

/** The table's rows: rank, composition, robots, cost, success, P within the deadline, RMST. */
function tableOf(view) {
  const head = ['rank', 'composition', 'robots', 'cost', 'success', 'P(everyone within deadline)', '95 % interval', 'RMST', '95 % CI', ''];
  const rows = view.table.map((r, i) => {
    const w = r.within_deadline;
    const pick = view.cheapest === r.team;
    return el('tr', { 'data-team': r.team, 'data-cheapest': pick ? '' : null, 'data-meets': r.meets_level ? '' : null, class: pick ? 'cheapest' : null },
      el('td', {}, String(i + 1)),
      el('td', {}, el('span', { class: 'dot', style: `background:${teamColor(r.team)}` }), ' ', teamLabel(r.team)),
      el('td', {}, `${r.uavs} + ${r.ugvs}`),
      el('td', {}, String(r.cost)),
      el('td', {}, `${r.succeeded}/${r.n}`),
      el('td', { 'data-p': w ? w.probability : null }, w ? fmtPct(w.probability) : '–'),
      el('td', {}, w ? `${fmtPct(w.ci95[0])}–${fmtPct(w.ci95[1])}` : '–'),
      el('td', {}, fmtS(r.rmst_s)),
      el('td', {}, r.rmst_ci95 ? `${fmtS(r.rmst_ci95[0])}–${fmtS(r.rmst_ci95[1])}` : '–'),
      el('td', {}, pick ? el('strong', {}, 'recommended: cheapest at the level') : r.meets_level ? 'meets the level' : ''));
  });
  return el('table', { class: 'data', id: 'report-table' },
    el('thead', {}, el('tr', {}, head.map((h) => el('th', { scope: 'col' }, h)))),
    el('tbody', {}, rows));
}

function mountReport(root, id, isCurrent) {
  const verdict = el('p', { class: 'verdict lead', id: 'report-verdict', 'data-verdict': '' }, 'Loading…');
  const head = el('div', { class: 'small muted', id: 'report-progress', role: 'status' });
  const warnings = el('ul', { class: 'warnings small', id: 'report-warnings' });
  const table = el('div', { class: 'table-wrap' });
  const chart = el('div', { id: 'report-chart' });
  const siteCanvas = el('canvas', { class: 'arena', role: 'img', 'aria-label': 'The report’s site (its first layout)' });
  const siteInfo = el('div', { class: 'muted small' });
  const site = el('section', { class: 'panel', id: 'report-site' }, el('h2', {}, 'The site'), el('div', { class: 'canvas-wrap' }, siteCanvas), siteInfo);
  root.append(el('div', { class: 'stack' },
    el('section', { class: 'panel stack' }, el('h2', {}, `Site report ${shortId(id)}`), verdict, head, warnings),
    el('section', { class: 'panel stack' }, el('h2', {}, 'Ranked'), table),
    el('section', { class: 'panel stack' }, el('h2', {}, 'Within the deadline'), chart),
    site));
  const arena = new ArenaView(siteCanvas, { maxHeightPx: 420 });
  let timer = null;

  function draw(view) {
    verdict.textContent = view.verdict;
    root.dataset.done = view.done ? 'true' : 'false';
    const c = view.counts;
    head.textContent = `${view.site.name}: ${view.site.arena_m[0]} × ${view.site.arena_m[1]} m · ${view.site.layouts} layouts × ${view.request.seeds.length} seeds × ${view.request.compositions.length} compositions = ${view.mission_count} missions · ${fmtPct(view.progress)} done (${c.finished} finished, ${c.running} running, ${c.queued} queued, ${c.failed} failed, ${c.cancelled} cancelled) · deadline ${view.deadline_s} s, level ${fmtPct(view.level)}`;
    warnings.replaceChildren(...view.warnings.map((w) => el('li', { 'data-warning': w.code }, w.message)));
    table.replaceChildren(tableOf(view));
    setChartWidth(chart.clientWidth || 640);
    const limit = Number(view.request.base.time_limit_s) || view.deadline_s;
    chart.replaceChildren(deadlineChart(
      view.curves.map((s) => ({ team: s.team, label: teamLabel(s.team), color: teamColor(s.team), curve: s.curve })),
      view.deadline_s,
      limit,
    ));
  }

  async function refresh() {
    try {
      const view = await get(`/api/reports/${id}`);
      if (!isCurrent()) return;
      draw(view);
      if (!view.done) timer = setTimeout(refresh, REFRESH_MS);
    } catch (e) {
      if (!isCurrent()) return;
      verdict.textContent = e instanceof ApiError && e.status === 404 ? `No report ${id}.` : `Could not load the report: ${e.message}`;
    }
  }
  refresh();
  get(`/api/reports/${id}/site`).then((s) => {
    if (!isCurrent()) return;
    arena.setScenario(s.scenario);
    site.dataset.shows = s.scenario.name;
    siteInfo.textContent = `${s.scenario.name} (layout ${s.index} of ${s.base}): ${s.scenario.victims.length} victims`;
  }).catch((e) => { siteInfo.textContent = `Could not load the site: ${e.message}`; });
  return () => clearTimeout(timer);
}

export function mount(root, { arg, isCurrent }) {
  if (arg) return mountReport(root, arg, isCurrent);
  return mountForm(root, isCurrent);
}
