// Mission history: GET /api/missions with filters (scenario, team, detector, status,
// batch; noise on the rows read, as the API has no such filter), newest first, each row
// named by the part of its id that differs (and its batch, team and seed), cursor pagination ("Load more"), live progress bars for queued
// and running missions (refreshed every 2 s while any is unfinished), links to the live
// view and the replay, cancel, and the CSV download of the same filter.

import { el, fmtS, fmtTime, query, shortId, statusCell, victimsReached, DETECTOR_LABEL, SERVICE_DEFAULTS } from '../util.js';
import { get, post, listScenarios } from '../api.js';
import { COMMON_COMPOSITIONS, teamColor, teamKey, teamLabel, teamName } from '../teams.js';

/** The team filter's choices: the common compositions, and the one in the URL if other. */
function teamOptions(current) {
  const names = ['uav_ugv', 'slam_ugv', ...COMMON_COMPOSITIONS.map(([k, m]) => teamName(k, m))];
  if (current) names.push(current);
  return [...new Set(names)].map((t) => [t, teamLabel(t)]);
}

const PAGE = 50;
const COLUMNS = ['mission', 'batch', 'status', 'victims reached', 'outcome', 'mission time', 'team (protocol)', 'scenario', 'detector', 'noise', 'seed', 'created', ''];

/** What a mission's protocol changes from the study's (planner, start, order, …), short. */
export function protocolNote(req) {
  const parts = [];
  if (req.ugv_start === 'after_search') parts.push('after search');
  if (req.ugv_planner && req.ugv_planner !== 'reference') parts.push(req.ugv_planner);
  if (req.uav_flight && req.uav_flight !== 'reference') parts.push(`UAV ${req.uav_flight}`);
  if (req.spotting && req.spotting !== 'reference') parts.push(`${req.spotting} spotting`);
  if (req.visit_order && req.visit_order !== 'fifo') parts.push(`${req.visit_order} first`);
  if (req.radio && req.radio.loss > 0) parts.push(`radio loss ${Math.round(req.radio.loss * 100)} %`);
  if (Number.isFinite(req.time_limit_s) && req.time_limit_s !== SERVICE_DEFAULTS.time_limit_s) parts.push(`${req.time_limit_s} s limit`);
  return parts.join(', ');
}
const REFRESH_MS = 2000;

function select(name, label, options, value) {
  return el(
    'div',
    { class: 'field' },
    el('label', { for: `flt-${name}` }, label),
    el(
      'select',
      { id: `flt-${name}`, name },
      el('option', { value: '' }, 'any'),
      options.map(([v, t]) => el('option', { value: v, selected: v === value }, t)),
    ),
  );
}

/** Mount the page; filters come from and go to the hash query (`#/missions?team=…`). */
export function mount(root, { params }) {
  const filters = {};
  for (const k of ['scenario', 'team', 'detector', 'status', 'batch']) filters[k] = params.get(k) || '';
  // Not an API filter: applied to the rows read.
  const noise = params.get('noise') || '';

  const scenarioBox = select('scenario', 'Scenario', filters.scenario ? [[filters.scenario, filters.scenario]] : [], filters.scenario);
  const batchIn = el('input', { type: 'text', id: 'flt-batch', name: 'batch', value: filters.batch, placeholder: 'batch id', size: 12 });
  const csv = el('a', { class: 'btn', download: 'missions.csv' }, 'Download CSV');
  const form = el(
    'form',
    { class: 'filters', 'aria-label': 'Filters' },
    scenarioBox,
    select('team', 'Team', teamOptions(filters.team), filters.team),
    select('detector', 'Detector', Object.entries(DETECTOR_LABEL), filters.detector),
    select('status', 'Status', ['queued', 'running', 'finished', 'failed', 'cancelled'].map((s) => [s, s]), filters.status),
    select('noise', 'Noise', [['on', 'on'], ['off', 'off']], noise),
    el('div', { class: 'field' }, el('label', { for: 'flt-batch' }, 'Batch'), batchIn),
    el('button', { type: 'submit' }, 'Apply'),
    csv,
  );
  const tbody = el('tbody', { id: 'missions-body' });
  // A batch's progress: missions ended of all (from GET /api/batches/{id}).
  const batchLine = el('span', { id: 'batch-progress', class: 'small' });
  const showBatch = () => {
    if (!filters.batch) return;
    get(`/api/batches/${encodeURIComponent(filters.batch)}`)
      .then((b) => {
        const c = b.counts || {};
        const ended = (c.finished || 0) + (c.failed || 0) + (c.cancelled || 0);
        batchLine.replaceChildren(`${ended} of ${b.mission_count} missions ended${c.running ? `, ${c.running} running` : ''}. `, el('progress', { max: b.mission_count || 1, value: ended, style: 'width:160px;vertical-align:middle', 'aria-label': `${ended} of ${b.mission_count} missions ended` }));
      })
      .catch(() => {});
  };
  const more = el('button', { type: 'button', hidden: true }, 'Load more');
  const info = el('div', { class: 'muted small', role: 'status' });
  const table = el(
    'table',
    { id: 'missions-table' },
    el(
      'thead',
      {},
      el(
        'tr',
        {},
        COLUMNS.map((h) =>
          el('th', { scope: 'col', class: h.endsWith(' time') ? 'num' : null }, h),
        ),
      ),
    ),
    tbody,
  );
  root.append(
    el(
      'div',
      {},
      el('h1', {}, 'Missions'),
      filters.batch
        ? el('p', {}, `Showing batch ${shortId(filters.batch)}. `, batchLine, ' ', el('a', { href: `#/compare${query({ batch: filters.batch })}` }, 'Compare the teams of this batch'), '.')
        : null,
      el('section', { class: 'panel' }, form, el('div', { class: 'table-wrap' }, table), info, more),
    ),
  );

  let closed = false;
  let next = null;
  let rows = [];
  let timer = 0;

  listScenarios()
    .then((list) => {
      const sel = scenarioBox.querySelector('select');
      sel.replaceChildren(el('option', { value: '' }, 'any'), list.map((s) => el('option', { value: s.name, selected: s.name === filters.scenario }, s.name)));
    })
    .catch(() => {});

  function apiParams(extra = {}) {
    return { ...filters, ...extra };
  }
  csv.href = `/api/missions.csv${query(apiParams())}`;

  function row(m) {
    const req = m.request || {};
    const r = m.result || {};
    const team = teamKey(req.team || m.team || r.team || '');
    const detector = req.detector || m.detector || 'frame';
    const cancel =
      m.status === 'queued' || m.status === 'running'
        ? el(
            'button',
            {
              type: 'button',
              onclick: async (ev) => {
                ev.target.disabled = true;
                try {
                  await post(`/api/missions/${encodeURIComponent(m.id)}/cancel`);
                  refresh();
                } catch (e) {
                  info.textContent = e.status === 401 ? 'Cancelling needs the API token: enter it on the Launch page.' : e.message;
                  ev.target.disabled = false;
                }
              },
            },
            'Cancel',
          )
        : null;
    const finished = !(m.status === 'queued' || m.status === 'running');
    const vr = victimsReached(r);
    const note = protocolNote(req);
    const noiseOn = !!(req.noise ?? (r.options && r.options.noise));
    const tr = el(
      'tr',
      { 'data-id': m.id, 'data-status': m.status, 'data-batch': m.batch_id || '', 'data-noise': noiseOn ? 'on' : 'off' },
      el('td', {}, el('a', { class: 'mission-id', href: finished ? `#/replay/${m.id}` : `#/live/${m.id}`, title: m.id }, shortId(m.id))),
      el('td', {}, m.batch_id ? el('a', { href: `#/missions${query({ batch: m.batch_id })}`, title: `batch ${m.batch_id}` }, shortId(m.batch_id)) : el('span', { class: 'muted' }, 'single')),
      el('td', {}, statusCell(m), m.error ? el('div', { class: 'small form-error' }, m.error.message || String(m.error)) : null),
      el('td', { class: 'num', ...(vr ? { 'data-reached': vr.reached, 'data-total': vr.total } : {}) }, vr ? `${vr.reached}/${vr.total}` : '–'),
      el('td', {}, r.outcome ? el('span', { class: `outcome outcome-${r.outcome}` }, r.outcome) : '–'),
      el('td', { class: 'num', title: `search ${fmtS(r.search_time_s)}, rescue ${fmtS(r.rescue_time_s)}` }, fmtS(r.mission_time_s)),
      el('td', { 'data-team': team, title: team }, el('span', { class: 'team-dot', style: `background:${teamColor(team)}` }), team ? teamLabel(team) : '–', note ? el('div', { class: 'small muted' }, note) : null),
      el('td', {}, req.scenario || (req.scenario_spec && req.scenario_spec.name) || m.scenario || r.scenario || '–'),
      el('td', { title: DETECTOR_LABEL[detector] || detector }, detector, detector === 'supervisor' ? [' ', el('span', { class: 'oracle' }, 'ORACLE')] : null),
      el('td', {}, noiseOn ? 'on' : 'off'),
      el('td', {}, String(req.seed ?? m.seed ?? r.seed ?? '–')),
      el('td', { class: 'small' }, fmtTime(m.created_at)),
      el('td', {}, el('a', { href: `#/live/${m.id}` }, 'live'), ' · ', el('a', { href: `#/replay/${m.id}` }, 'replay'), cancel ? [' ', cancel] : null),
    );
    // Column names on the cells, for the stacked phone layout.
    [...tr.children].forEach((td, i) => td.setAttribute('data-label', COLUMNS[i]));
    return tr;
  }

  const noiseOf = (m) => !!((m.request && m.request.noise) ?? (m.result && m.result.options && m.result.options.noise));
  function render() {
    const shown = noise ? rows.filter((m) => noiseOf(m) === (noise === 'on')) : rows;
    tbody.replaceChildren(...shown.map(row));
    if (!shown.length) {
      tbody.append(
        el('tr', {}, el('td', { colspan: COLUMNS.length, class: 'empty' }, 'No missions match. ', el('a', { href: '#/launch' }, 'Launch one'), '.')),
      );
    }
    more.hidden = !next;
    info.textContent = shown.length ? `${shown.length} mission${shown.length === 1 ? '' : 's'} shown, newest first${noise ? ` (noise ${noise}, of ${rows.length} read)` : ''}.` : '';
  }

  async function load(append) {
    try {
      const r = await get(`/api/missions${query(apiParams({ limit: PAGE, next: append ? next : '' }))}`);
      if (closed) return;
      rows = append ? rows.concat(r.missions || r.items || []) : r.missions || r.items || [];
      next = r.next || null;
      render();
    } catch (e) {
      info.textContent = e.message;
    }
    schedule();
  }

  /** Re-read the rows already shown (same count) to update progress. */
  async function refresh() {
    showBatch();
    try {
      const r = await get(`/api/missions${query(apiParams({ limit: Math.min(500, Math.max(PAGE, rows.length)) }))}`);
      if (closed) return;
      rows = r.missions || r.items || [];
      next = r.next || null;
      render();
    } catch (e) {
      info.textContent = e.message;
    }
    schedule();
  }

  function schedule() {
    clearTimeout(timer);
    if (closed) return;
    if (rows.some((m) => m.status === 'queued' || m.status === 'running')) timer = setTimeout(refresh, REFRESH_MS);
  }

  form.addEventListener('submit', (ev) => {
    ev.preventDefault();
    const data = new FormData(form);
    const q = {};
    for (const k of ['scenario', 'team', 'detector', 'status', 'batch', 'noise']) q[k] = (data.get(k) || '').toString().trim();
    location.hash = `#/missions${query(q)}`;
  });
  more.addEventListener('click', () => load(true));
  load(false);
  showBatch();

  return () => {
    closed = true;
    clearTimeout(timer);
  };
}
