// Sweeps: the list (#/sweeps?tag=…), one sweep (#/sweeps/{id}) and the sweep form the
// Launch page shows in its Sweep mode.
//
// A sweep's page draws what GET /api/sweeps/{id} computed: a statistic against one axis
// (one line per team with its 95 % band; the other axes held at chosen values), a heat
// map over two axes (the UAV/SLAM RMST ratio or a team's success rate), the precision
// curve ("have I run enough seeds?"), the grid as a table and as CSV, and batch control
// (cancel, retry, extend, tags and note). It refreshes until the sweep is done.

import { el, fmtN, fmtPct, fmtS, fmtTime, shortId, SERVICE_DEFAULTS, MAX_TIME_LIMIT_S } from '../util.js';
import { floorFields, recordingField, teamPicker } from '../forms.js';
import { isDroneTeam, teamColor, teamLabel } from '../teams.js';
import { ApiError, get, listScenarios, patch, post } from '../api.js';
import { crossoverChart, heatMap, lineBandChart, setChartWidth } from '../charts.js';
import { numberError, plainMessage, wholeNumberError } from '../words.js';
import { dashboardNotes, ratioReading } from '../verdict.js';
import { ratioCell } from './compare.js';

const REFRESH_MS = 2000;

/** Axes whose values are layout seeds: categories (unrelated floors), not quantities. */
export const LAYOUT_SEED_AXES = ['generator.seed', 'layouts.seed'];

/** A team's name at a point (what the `uavs`, `ugvs`, `ugv_controller` axes made it). */
const teamAt = (p, t) => (p && p.teams && p.teams[t] && p.teams[t].team) || t;

/** "A ÷ B" of a comparison (`first` ÷ `second`, the drone team first), at point `p`. */
export function sidesOf(c, p) {
  return [teamLabel(teamAt(p, c.first)), teamLabel(teamAt(p, c.second))];
}

/** The statistics a line can show: how to read each from a point's team (or comparison). */
export const STATS = {
  rmst_s: { label: 'RMST to full rescue, s (failures counted)', short: 'RMST, s', team: true, get: (t) => [t.rmst_s, t.rmst_ci95] },
  success_rate: { label: 'success rate (Wilson 95 % CI)', short: 'success rate', team: true, get: (t) => [t.success_rate, t.success_ci95], yMin: 0, yMax: 1 },
  mean_s: { label: 'mean mission time, s (successful runs only)', short: 'mean time, s', team: true, get: (t) => [t.mean_s, t.ci95] },
  ratio: { label: 'RMST ratio of each team against the reference (drone team ÷ ground team)', short: 'ratio, ×', team: false, get: (c) => (c && c.rmst ? [c.rmst.ratio, c.rmst.ratio_ci95] : [null, null]), reference: 1 },
};

/** What a heat map can show per cell: each comparison's ratio, each team's success rate. */
export function heatOptions(view) {
  const p0 = view.points[0];
  const out = {};
  for (const c of (p0 && p0.comparisons) || []) {
    const [a, b] = sidesOf(c, p0);
    out[`ratio:${c.team}`] = { label: `RMST ratio ${a} ÷ ${b} (< 1: ${a} is done sooner)`, get: (p) => { const q = cmpOf(p, c.team); return q && q.rmst ? q.rmst.ratio : null; }, center: 1, cmp: c.team };
  }
  for (const t of view.request.teams) {
    out[`success:${t}`] = { label: `success rate, ${teamLabel(t)}`, get: (p) => (p.teams[t] ? p.teams[t].success_rate : null) };
  }
  return out;
}

/** A point's comparison of `team` with the reference. */
const cmpOf = (p, team) => ((p && p.comparisons) || []).find((c) => c.team === team) || null;

// An axis value as shown: null (no limit) reads "none".
const show = (v) => (v === null ? 'none' : typeof v === 'string' ? v : JSON.stringify(v));
const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);

/** The points whose other axes hold the `fixed` values, ordered along `axis`. */
export function slice(view, axis, fixed) {
  const values = view.request.axes.find((a) => a.name === axis).values;
  return values.map((v) =>
    view.points.find((p) => same(p.values[axis], v) && Object.entries(fixed).every(([k, f]) => k === axis || same(p.values[k], f))),
  );
}

function select(name, label, options, value, onchange) {
  const s = el('select', { name, id: `sw-${name}`, onchange }, options.map(([v, t]) => el('option', { value: v, selected: v === value }, t)));
  return el('label', { class: 'inline' }, `${label} `, s);
}

// ---- one sweep ----

function mountSweep(root, id, isCurrent) {
  const head = el('div', { class: 'panel stack' });
  const verdicts = el('div', { class: 'panel stack', id: 'sweep-verdicts', hidden: true });
  const crossing = el('div', { class: 'panel stack', id: 'sweep-crossovers', hidden: true });
  const charts = el('div', { class: 'panel stack', id: 'sweep-charts' });
  const table = el('div', { class: 'panel', id: 'sweep-table' });
  root.append(el('div', { class: 'stack' }, head, crossing, verdicts, charts, table));
  const state = { stat: 'rmst_s', axis: null, fixed: {}, heat: 'ratio', hx: null, hy: null, crossover: 0 };
  let view = null;
  let timer = null;

  const redraw = () => {
    if (!view) return;
    setChartWidth(charts.clientWidth - 32);
    drawHead();
    drawCrossovers();
    drawVerdicts();
    drawCharts();
    drawTable();
  };

  function drawHead() {
    const c = view.counts;
    const message = el('span', { class: 'small muted', role: 'status', id: 'sweep-note' });
    const extendIn = el('input', { type: 'number', min: 1, max: 10000, value: 5, style: 'width:6em', 'aria-label': 'seeds to add', id: 'sw-extend' });
    const act = (label, path, body, done, check = () => null) =>
      el('button', {
        type: 'button',
        onclick: async () => {
          const problem = check();
          extendIn.removeAttribute('aria-invalid');
          if (problem) {
            message.textContent = problem;
            extendIn.setAttribute('aria-invalid', 'true');
            extendIn.focus();
            return;
          }
          try {
            const r = await post(`/api/sweeps/${id}/${path}`, body());
            message.textContent = done(r);
            refresh();
          } catch (e) {
            message.textContent = e instanceof ApiError && e.field ? plainMessage(e.message, e.field === 'count' ? 'Seeds to add' : `The field ${e.field}`) : e.message;
          }
        },
      }, label);
    const tagsIn = el('input', { type: 'text', value: view.tags.join(', '), 'aria-label': 'tags, comma separated', style: 'width:16em' });
    const noteIn = el('input', { type: 'text', value: view.note, 'aria-label': 'note', style: 'width:24em' });
    const save = el('button', {
      type: 'button',
      onclick: async () => {
        const tags = tagsIn.value.split(',').map((t) => t.trim()).filter(Boolean);
        try {
          await patch(`/api/sweeps/${id}`, { tags, note: noteIn.value });
          message.textContent = 'tags and note saved';
          refresh();
        } catch (e) {
          message.textContent = e instanceof ApiError && e.field ? plainMessage(e.message, e.field.startsWith('tags') ? 'Tags' : e.field === 'note' ? 'The note' : `The field ${e.field}`) : e.message;
        }
      },
    }, 'Save');
    const axes = view.request.axes.map((a) => `${a.name} ${axisRange(a.values)}`).join(' × ') || 'no axes';
    head.replaceChildren(
      el('h1', {}, `Sweep ${shortId(id)}`),
      el('p', { class: 'muted small' }, `${axes}; teams ${view.request.teams.map(teamLabel).join(', ')}; ${view.request.seeds.length} seeds; created ${fmtTime(view.created_at)}`),
      el('div', { class: 'toolbar' },
        el('progress', { max: 1, value: view.progress, 'aria-label': `progress ${Math.round(view.progress * 100)} %` }),
        el('span', { id: 'sweep-counts' }, `${c.finished} finished, ${c.running} running, ${c.queued} queued, ${c.failed} failed, ${c.cancelled} cancelled of ${view.mission_count}`),
        view.done ? el('span', { class: 'pill status-finished' }, 'done') : null,
      ),
      el('div', { class: 'toolbar' },
        act('Cancel', 'cancel', () => ({}), (r) => `${r.cancelled} cancelled, ${r.stopping} stopping`),
        act('Retry failed and cancelled', 'retry', () => ({}), (r) => `${r.queued} missions queued again`),
        act('Add seeds', 'extend', () => ({ count: Number(extendIn.value) }), (r) => `seeds ${r.seeds[0]}…${r.seeds[r.seeds.length - 1]} added (${r.queued} missions)`, () => wholeNumberError(extendIn.value, 'Seeds to add', { min: 1, max: 10000 })),
        extendIn,
        el('a', { class: 'btn', href: `/api/sweeps/${id}/points.csv`, download: `sweep-${shortId(id)}.csv` }, 'Download CSV'),
      ),
      el('div', { class: 'toolbar' }, el('label', { class: 'inline' }, 'Tags ', tagsIn), el('label', { class: 'inline' }, 'Note ', noteIn), save, message),
    );
  }

  /** The crossover first: where the drone pays off along a numeric axis, the sentence
   * leading, its warnings, the ratio on a log scale with the crossing and its interval,
   * and beside it the probabilities of reaching everyone within the deadline. */
  function drawCrossovers() {
    const all = view.crossovers || [];
    crossing.hidden = !all.length;
    if (!all.length) return;
    if (state.crossover >= all.length) state.crossover = 0;
    const c = all[state.crossover];
    const held = Object.entries(c.values || {}).map(([k, v]) => `${k} = ${show(v)}`).join(', ');
    const name = (x) => `${teamLabel(x.first)} ÷ ${teamLabel(x.second)} along ${x.axis}${Object.keys(x.values || {}).length ? ` (${Object.entries(x.values).map(([k, v]) => `${k} = ${show(v)}`).join(', ')})` : ''}`;
    const pick = all.length > 1
      ? select('crossover', 'Crossover of', all.map((x, i) => [String(i), name(x)]), String(state.crossover), (e) => { state.crossover = Number(e.target.value); redraw(); })
      : null;
    const within = (side) => c.points.map((p) => { const w = p[side]; return { value: w ? w.probability : null, ci95: w ? w.ci95 : null }; });
    const r = c.rmst_ratio;
    const fmtX = (v) => (Number.isFinite(v) ? `${+v.toPrecision(3)}` : '—');
    crossing.replaceChildren(...[
      el('h2', {}, 'Where the drone pays off'),
      el('p', { class: 'verdict crossover-sentence', 'data-crossover': Number.isFinite(r.value) ? String(r.value) : '', 'data-team': c.team }, c.sentence),
      ...c.warnings.map((w) => el('p', { class: 'warning small', 'data-warning': w.code }, w.message)),
      pick,
      held ? el('p', { class: 'small muted crossover-held' }, `The other axes are held at ${held}.`) : null,
      el('p', { class: 'small muted' }, `Paired RMST ratio of ${teamLabel(c.first)} ÷ ${teamLabel(c.second)} (failures counted; below 1: ${teamLabel(c.first)} sooner) with its 95 % layout-bootstrap band. ${Number.isFinite(r.value) ? `It crosses 1 at ${c.axis} = ${fmtX(r.value)}${Array.isArray(r.ci95) ? ` (95 % interval ${fmtX(r.ci95[0])}–${fmtX(r.ci95[1])})` : ''}; ${fmtPct(r.no_crossing_share)} of layout resamples do not cross.` : ''}`),
      crossoverChart(c.points, r, { xLabel: c.axis, label: `${teamLabel(c.first)} ÷ ${teamLabel(c.second)}`, color: teamColor(c.first) }),
      el('h3', {}, `Everyone reached within ${fmtS(c.deadline_s, 0)}`),
      el('p', { class: 'small muted' }, `Per axis value, the Kaplan–Meier probability that a run reaches every victim within the deadline, with its 95 % interval.${Number.isFinite(c.deadline.value) ? ` The two cross at ${c.axis} = ${fmtX(c.deadline.value)}${Array.isArray(c.deadline.ci95) ? ` (95 % interval ${fmtX(c.deadline.ci95[0])}–${fmtX(c.deadline.ci95[1])})` : ''}.` : ''}`),
      lineBandChart([
        { key: `within:${c.first}`, label: teamLabel(c.first), color: teamColor(c.first), points: within('first_within') },
        { key: `within:${c.second}`, label: teamLabel(c.second), color: teamColor(c.second), points: within('second_within') },
      ], c.points.map((p) => p.x), { xLabel: c.axis, yLabel: `P(everyone within ${fmtS(c.deadline_s, 0)})`, yTitle: 'probability', yMin: 0, yMax: 1 }),
    ].filter(Boolean));
  }

  /** One comparison's verdict cell: the service's sentence, the dashboard's bound reading. */
  function verdictCell(g, c, p) {
    const reading = ratioReading(g);
    const bound = reading && reading.kind !== 'value';
    const [a, b] = sidesOf(c, p);
    return [
      g.verdict ? el('div', { class: 'verdict', 'data-verdict': '', 'data-team': c.team }, g.verdict) : null,
      bound ? el('div', { class: 'ratio-bound', 'data-bound': reading.kind, 'data-ratio': reading.ratio }, el('span', { class: 'bound-tag' }, reading.kind === 'both' ? 'no ratio' : 'bound'), ' ', reading.kind === 'both' ? 'neither team rescued everyone within the limit' : reading.kind === 'upper' ? `${a} ÷ ${b} ${reading.short}: ${b} never rescued everyone` : `${a} ÷ ${b} ${reading.short}: ${a} never rescued everyone`) : null,
    ];
  }

  /** Verdict first: the pooled verdicts over a layout-seed axis (one experiment over many
   * layouts), then a line per point and comparison with something to say — the service's
   * verdict and warnings when it sends them, else the dashboard's reading of a ratio that
   * is a bound. */
  function drawVerdicts() {
    const names = Object.fromEntries(view.request.axes.map((a) => [a.name, a]));
    const label = (values) => Object.entries(values).filter(([k]) => names[k]).map(([k, v]) => `${k} = ${show(v)}`).join(', ') || 'the base';
    let flat = 0;
    const pooled = (view.pooled || []).flatMap((q) => q.comparisons.map((c) => {
      const p = { teams: q.teams };
      const g = asGroup(c, p);
      return el('tr', { class: 'sweep-pooled', 'data-pooled': q.points.join(','), 'data-team': c.team },
        el('td', {}, `${q.points.length} layouts`),
        el('td', {}, `${label(q.values) === 'the base' ? '' : `${label(q.values)}; `}${q.over} pooled`),
        el('td', {}, verdictCell(g, c, p), g.paired ? el('div', { class: 'small muted', 'data-pairs': g.paired.pairs }, `${g.paired.pairs} pairs on ${g.paired.layouts} layouts; intervals resample layouts`) : null),
        el('td', {}, (c.warnings || []).map((w) => el('div', { class: 'warning-line', 'data-warning': w.code || 'warning' }, `⚠ ${w.message || w.code}`))),
      );
    }));
    const rows = view.points.flatMap((p) => (p.comparisons || []).map((c) => {
      const g = asGroup(c, p);
      const reading = ratioReading(g);
      if (dashboardNotes(g).length) flat += 1;
      const bound = reading && reading.kind !== 'value';
      if (!g.verdict && !(g.warnings && g.warnings.length) && !bound) return null;
      return el('tr', { class: 'sweep-verdict', 'data-point': p.index, 'data-team': c.team },
        el('td', {}, `#${p.index}`),
        el('td', {}, label(p.values)),
        el('td', {}, verdictCell(g, c, p)),
        el('td', {}, (g.warnings || []).map((w) => el('div', { class: 'warning-line', 'data-warning': w.code || 'warning' }, `⚠ ${w.message || w.code}`))),
      );
    })).filter(Boolean);
    const max = 12;
    verdicts.hidden = !rows.length && !flat && !pooled.length;
    verdicts.replaceChildren(...[
      pooled.length ? el('h2', {}, 'Verdict over the layouts') : null,
      pooled.length ? el('p', { class: 'small muted' }, `The points differ only in ${view.pooled[0].over}, a layout seed: their runs are one experiment on as many layouts, compared pair by pair (same layout, same seed), with intervals from resampling layouts.`) : null,
      pooled.length ? el('div', { class: 'table-wrap' }, el('table', { class: 'data verdicts', id: 'sweep-pooled' }, el('tbody', {}, pooled))) : null,
      el('h2', {}, pooled.length ? 'Verdicts per layout' : 'Verdicts'),
      rows.length ? el('div', { class: 'table-wrap' }, el('table', { class: 'data verdicts' }, el('tbody', {}, rows.slice(0, max)))) : null,
      rows.length > max ? el('p', { class: 'small muted' }, `… and ${rows.length - max} more: see the grid below.`) : null,
      flat ? el('p', { class: 'small muted', 'data-note': 'no_variation' }, `${flat} comparisons at ${view.points.length} points have intervals of zero width: their runs do not vary between seeds${view.request.base && view.request.base.noise ? '' : ' (sensor noise is off)'}, so more seeds add nothing there.`) : null,
    ].filter(Boolean));
  }

  function drawCharts() {
    const axes = view.request.axes;
    const teams = view.request.teams;
    const p0 = view.points[0];
    const comparisons = (p0 && p0.comparisons) || [];
    charts.replaceChildren();
    if (!axes.length) {
      charts.append(el('p', {}, 'A sweep without axes has one point: see the table below.'));
      return;
    }
    // The default axis is one that varies (one value draws one dot), a quantity before a
    // layout seed (a category: its points are floors, not a trend).
    const varying = axes.filter((a) => a.values.length > 1);
    const byKind = [...varying.filter((a) => !LAYOUT_SEED_AXES.includes(a.name)), ...varying.filter((a) => LAYOUT_SEED_AXES.includes(a.name))];
    if (!state.axis || !axes.some((a) => a.name === state.axis)) state.axis = (byKind[0] || axes[0]).name;
    for (const a of axes) if (!(a.name in state.fixed)) state.fixed[a.name] = a.values[0];
    const held = (except) => axes.filter((a) => !except.includes(a.name) && a.values.length > 1);
    const fixers = (except) => held(except).map((a) =>
      select(`fix-${a.name}`, `at ${a.name} =`, a.values.map((v, i) => [String(i), show(v)]), String(a.values.findIndex((v) => same(v, state.fixed[a.name]))), (e) => { state.fixed[a.name] = a.values[Number(e.target.value)]; redraw(); }),
    );
    const heldText = (except) => {
      const h = held(except);
      return h.length ? el('p', { class: 'small muted held', 'data-held': h.map((a) => a.name).join(',') }, `The other axes are held at ${h.map((a) => `${a.name} = ${show(state.fixed[a.name])}`).join(', ')} (change them above).`) : null;
    };
    const controls = el('div', { class: 'toolbar' },
      select('stat', 'Show', Object.entries(STATS).filter(([k]) => k !== 'ratio' || comparisons.length).map(([k, s]) => [k, s.label]), state.stat, (e) => { state.stat = e.target.value; redraw(); }),
      select('axis', 'against', axes.map((a) => [a.name, a.name]), state.axis, (e) => { state.axis = e.target.value; redraw(); }),
      fixers([state.axis]),
    );
    if (state.stat === 'ratio' && !comparisons.length) state.stat = 'rmst_s';
    const stat = STATS[state.stat];
    const xs = axes.find((a) => a.name === state.axis).values;
    const pts = slice(view, state.axis, state.fixed);
    const series = stat.team
      ? teams.map((team) => ({
        key: team,
        label: teamLabel(teamAt(p0, team)),
        color: teamColor(team),
        points: pts.map((p) => { const [value, ci95] = p && p.teams[team] ? stat.get(p.teams[team]) : [null, null]; return { value, ci95 }; }),
      }))
      : comparisons.map((c) => ({
        key: `ratio:${c.team}`,
        label: sidesOf(c, p0).join(' ÷ '),
        color: teamColor(c.team === c.first ? c.second : c.team),
        points: pts.map((p) => { const [value, ci95] = stat.get(cmpOf(p, c.team)); return { value, ci95 }; }),
      }));
    const categorical = LAYOUT_SEED_AXES.includes(state.axis);
    // (`append` would write a null as the text "null": the absent parts are dropped.)
    charts.append(...[
      el('h2', {}, 'Against one axis'),
      controls,
      heldText([state.axis]),
      categorical ? el('p', { class: 'small muted', 'data-note': 'categorical' }, `${state.axis} is a layout seed: each value is a different floor, so its points are not joined as a trend. The verdict over the layouts above pools them.`) : null,
      lineBandChart(series, xs, { xLabel: state.axis, yLabel: stat.label, yTitle: stat.short, yMin: stat.yMin, yMax: stat.yMax, reference: stat.reference, categorical }),
    ].filter(Boolean));
    // The heat map's two axes are quantities first; a layout seed is held (and pooled above).
    const two = byKind;
    if (two.length >= 2) {
      const heat = heatOptions(view);
      if (!heat[state.heat]) state.heat = Object.keys(heat)[0];
      if (!state.hx || !two.some((a) => a.name === state.hx)) state.hx = two[Math.min(1, two.length - 1)].name;
      if (!state.hy || state.hy === state.hx || !two.some((a) => a.name === state.hy)) state.hy = two.find((a) => a.name !== state.hx).name;
      const h = heat[state.heat];
      const xv = axes.find((a) => a.name === state.hx).values;
      const yv = axes.find((a) => a.name === state.hy).values;
      const pointAt = (i, j) => view.points.find((q) => same(q.values[state.hx], xv[i]) && same(q.values[state.hy], yv[j]) && axes.every((a) => a.name === state.hx || a.name === state.hy || same(q.values[a.name], state.fixed[a.name])));
      const cell = (i, j) => {
        const p = pointAt(i, j);
        return p ? h.get(p) : null;
      };
      // A ratio where a team never rescued everyone is a bound: say so in the cell.
      const mark = (i, j) => {
        const p = pointAt(i, j);
        const c = p && h.cmp ? cmpOf(p, h.cmp) : null;
        const r = c ? ratioReading(asGroup(c, p)) : null;
        return r ? ({ upper: '≤ ', lower: '≥ ', both: '? ' }[r.kind] || '') : '';
      };
      charts.append(...[
        el('h2', {}, 'Over two axes'),
        el('div', { class: 'toolbar' },
          select('heat', 'Show', Object.entries(heat).map(([k, q]) => [k, q.label]), state.heat, (e) => { state.heat = e.target.value; redraw(); }),
          select('hx', 'across', two.map((a) => [a.name, a.name]), state.hx, (e) => { state.hx = e.target.value; redraw(); }),
          select('hy', 'down', two.filter((a) => a.name !== state.hx).map((a) => [a.name, a.name]), state.hy, (e) => { state.hy = e.target.value; redraw(); }),
          fixers([state.hx, state.hy]),
        ),
        heldText([state.hx, state.hy]),
        heatMap(xv.map(show), yv.map(show), cell, { xLabel: state.hx, yLabel: state.hy, label: `${h.label}${h.cmp ? '; ≤ / ≥: a bound (a team never rescued everyone), ?: neither did' : ''}`, center: h.center, mark }),
      ].filter(Boolean));
    }
    const prec = view.precision.filter((p) => Number.isFinite(p.half_width));
    const widths = prec.map((p) => p.half_width);
    const firstPair = comparisons.length ? sidesOf(comparisons[0], p0).join(' ÷ ') : 'the teams';
    // Flat (every run alike) or empty: nothing to read, so a sentence instead of a line.
    const flat = widths.length >= 2 && Math.max(...widths) - Math.min(...widths) < 1e-9;
    if (flat) {
      charts.append(el('h2', {}, 'Have I run enough seeds?'), el('p', { class: 'muted', id: 'precision-flat' }, `The 95 % interval's half-width is ${fmtN(widths[0], 3)} after every number of seeds: the runs do not vary between seeds (noise off?), so more seeds will not narrow it.`));
    } else if (prec.length >= 2) {
      charts.append(
        el('h2', {}, 'Have I run enough seeds?'),
        el('p', { class: 'small muted' }, `The widest half-width over the points of the 95 % CI of the RMST ratio of the drone team ÷ the ground team (${firstPair}), after the first n seeds.`),
        lineBandChart([{ key: 'precision', label: 'half-width', color: '#333', points: prec.map((p) => ({ value: p.half_width, ci95: null })) }], prec.map((p) => p.seeds), { xLabel: 'seeds run', yLabel: 'widest CI half-width of the RMST ratio', yTitle: 'half-width, ×', yMin: 0 }),
      );
    }
  }

  function drawTable() {
    const axes = view.request.axes.map((a) => a.name);
    const teams = view.request.teams;
    const p0 = view.points[0];
    const comparisons = (p0 && p0.comparisons) || [];
    const rows = view.points.map((p) =>
      el('tr', { 'data-point': p.index },
        el('td', {}, p.index),
        axes.map((a) => el('td', {}, show(p.values[a]))),
        el('td', {}, p.scenario),
        teams.map((t) => {
          const x = p.teams[t];
          return [el('td', { 'data-team': t, title: x ? x.team : t }, x && x.n ? `${x.succeeded}/${x.n} (${fmtPct(x.success_rate)})` : '–'), el('td', {}, fmtS(x && x.rmst_s))];
        }),
        comparisons.map((c0) => {
          const c = cmpOf(p, c0.team);
          return [el('td', { 'data-ratio-of': c0.team }, c ? ratioCell(asGroup(c, p)) : '–'), el('td', {}, c && c.first_sooner_a12 ? fmtN(c.first_sooner_a12.a12, 3) : '–')];
        }),
      ),
    );
    table.replaceChildren(
      el('h2', {}, 'Grid'),
      el('p', { class: 'small muted' }, `RMST: restricted mean time to full rescue up to the time limit, every run counted (one that did not rescue everyone counts as not done by the limit). Every team is compared with ${teamLabel(teams[refIndex(view.request)])}; a ratio divides the drone team's time by the ground team's. A12: probability that a run of the first team rescues everyone sooner than one of the second.`),
      el('div', { class: 'table-wrap' }, el('table', { class: 'data', id: 'sweep-grid' },
        el('thead', {}, el('tr', {}, el('th', {}, '#'), axes.map((a) => el('th', {}, a)), el('th', {}, 'scenario'),
          teams.map((t) => [el('th', {}, `${teamLabel(teamAt(p0, t))} success`), el('th', {}, `${teamLabel(teamAt(p0, t))} RMST`)]),
          comparisons.map((c) => { const n = sidesOf(c, p0).join(' ÷ '); return [el('th', {}, `${n} RMST ratio`), el('th', {}, `A12 (${n})`)]; }))),
        el('tbody', {}, rows))),
    );
  }

  async function refresh() {
    clearTimeout(timer);
    try {
      view = await get(`/api/sweeps/${id}`);
      if (!isCurrent()) return;
      redraw();
      if (!view.done) timer = setTimeout(refresh, REFRESH_MS);
    } catch (e) {
      if (!isCurrent()) return;
      head.replaceChildren(el('h1', {}, `Sweep ${shortId(id)}`), el('p', { class: 'form-error', role: 'alert' }, e.message));
    }
  }
  refresh();
  return () => clearTimeout(timer);
}

/** The index of a sweep request's reference team (as the service picks it). */
export function refIndex(req) {
  const teams = req.teams || [];
  const r = req.reference ? teams.indexOf(req.reference) : -1;
  if (r >= 0) return r;
  const d = teams.findIndex((t) => isDroneTeam(t));
  return d >= 0 ? d : 0;
}

/** A comparison of a sweep point (`c`, one of `p.comparisons`) in the shape of a
 * comparison group (for the verdict block): its first side where the drone team is. */
export function asGroup(c, p) {
  const team = (t) => t && { n: t.n, succeeded: t.succeeded, rmst: t.rmst_s, rmst_ci95: t.rmst_ci95 };
  return {
    protocol: null,
    teams: { uav_ugv: team(p.teams[c.first]), slam_ugv: team(p.teams[c.second]) },
    rmst: c.rmst || null,
    verdict: typeof c.verdict === 'string' ? c.verdict : null,
    warnings: Array.isArray(c.warnings) ? c.warnings : null,
    paired: c.paired || null,
  };
}

// ---- the list ----

/**
 * An axis's values in few words: `0–0.5 (3 values)` for numbers, the list itself for up
 * to four words (`on_report, after_search`), else the first two and a count.
 */
export function axisRange(values) {
  const vs = values || [];
  if (vs.length && vs.every((v) => Number.isFinite(v))) {
    const lo = Math.min(...vs);
    const hi = Math.max(...vs);
    return vs.length === 1 ? `= ${lo}` : `${lo}–${hi} (${vs.length} values)`;
  }
  if (vs.length <= 4) return `∈ {${vs.map(show).join(', ')}}`;
  return `∈ {${vs.slice(0, 2).map(show).join(', ')}, … ${vs.length} values}`;
}

function mountList(root, params) {
  const tag = params.get('tag') || '';
  const tagIn = el('input', { type: 'text', value: tag, placeholder: 'tag', 'aria-label': 'filter by tag' });
  const body = el('tbody');
  root.append(
    el('div', { class: 'panel stack' },
      el('h1', {}, 'Sweeps'),
      el('form', { class: 'toolbar', onsubmit: (e) => { e.preventDefault(); location.hash = `#/sweeps${tagIn.value ? `?tag=${encodeURIComponent(tagIn.value)}` : ''}`; } },
        tagIn, el('button', { type: 'submit' }, 'Filter'), el('a', { class: 'btn primary', href: '#/launch?mode=sweep' }, 'New sweep')),
      el('div', { class: 'table-wrap' }, el('table', { class: 'data', id: 'sweep-list' },
        el('thead', {}, el('tr', {}, ['sweep', 'what it swept', 'teams', 'seeds', 'created', 'tags', 'note', 'missions', 'progress'].map((h) => el('th', {}, h)))),
        body)),
    ),
  );
  get(`/api/sweeps${tag ? `?tag=${encodeURIComponent(tag)}` : ''}`)
    .then((r) => {
      // The list does not carry each sweep's request: read it per sweep (the first 40).
      const axesCell = (s, i) => {
        const td = el('td', { class: 'sweep-axes', 'data-sweep': s.id }, i < 40 ? '…' : '–');
        const teamsTd = el('td', {}, '');
        const seedsTd = el('td', { class: 'num' }, '');
        if (i < 40) {
          get(`/api/sweeps/${s.id}`)
            .then((v) => {
              const axes = v.request.axes || [];
              td.replaceChildren(...(axes.length ? axes.flatMap((a, k) => [k ? ' × ' : '', el('span', { 'data-axis': a.name }, `${a.name} ${axisRange(a.values)}`)]) : ['no axes (one point)']));
              teamsTd.textContent = (v.request.teams || []).map(teamLabel).join(', ');
              seedsTd.textContent = String((v.request.seeds || []).length);
            })
            .catch(() => { td.textContent = '–'; });
        }
        return [td, teamsTd, seedsTd];
      };
      body.replaceChildren(...r.items.map((s, i) =>
        el('tr', { 'data-sweep': s.id },
          el('td', {}, el('a', { href: `#/sweeps/${s.id}`, title: s.id }, shortId(s.id))),
          axesCell(s, i),
          el('td', {}, fmtTime(s.created_at)),
          el('td', {}, s.tags.map((t) => el('a', { class: 'pill', href: `#/sweeps?tag=${encodeURIComponent(t)}` }, t))),
          el('td', {}, s.note),
          el('td', {}, s.mission_count),
          el('td', {}, s.done ? 'done' : fmtPct(s.progress)),
        )));
      if (!r.items.length) body.append(el('tr', {}, el('td', { colspan: 9, class: 'muted' }, 'No sweeps yet.')));
    })
    .catch((e) => body.replaceChildren(el('tr', {}, el('td', { colspan: 9, class: 'form-error' }, e.message))));
}

/** Mount #/sweeps (the list) or #/sweeps/{id} (one sweep). */
export function mount(root, { arg, params, isCurrent }) {
  if (arg) return mountSweep(root, arg, isCurrent);
  mountList(root, params);
  return null;
}

// ---- the form (Launch page, Sweep mode) ----

const AXIS_NAMES = ['radio.loss', 'radio.latency_steps', 'radio.range_m', 'detector', 'ugv_start', 'noise', 'time_limit_s', 'ugv_planner', 'uav_flight', 'spotting', 'visit_order', 'approach_limit_m', 'avoid_timeout_s', 'scenario', 'generator.rocks', 'generator.victims', 'generator.seed', 'generator.arena_size_m'];

/** Parse an axis's text: `a, b, c` (numbers, true/false, null or words) or `from:to:step`. */
export function parseAxis(text) {
  const t = text.trim();
  const range = t.match(/^(-?[\d.]+)\s*:\s*(-?[\d.]+)\s*:\s*(-?[\d.]+)$/);
  if (range) return { from: Number(range[1]), to: Number(range[2]), step: Number(range[3]) };
  return t.split(',').map((s) => s.trim()).filter((s) => s !== '').map((s) => {
    if (s === 'true' || s === 'false') return s === 'true';
    if (s === 'null') return null;
    const n = Number(s);
    return Number.isFinite(n) ? n : s;
  });
}

/** The sweep form: a base, up to three axes, teams and seeds; Preview, then Launch. Every
 * error is a sentence next to the field it names (the form's own checks first, then the
 * API's 422 in plain words); the defaults are the service's, as on the mission form. */
export function mountForm(root) {
  const errSlot = (name) => el('div', { class: 'field-error', id: `sw-err-${name}`, role: 'alert', 'data-field': name });
  const errs = {};
  const slot = (name) => (errs[name] = errs[name] || errSlot(name));
  const scenarioSel = el('select', { name: 'scenario', id: 'sw-scenario', 'aria-describedby': 'sw-err-scenario' });
  const limitIn = el('input', { type: 'number', name: 'time_limit_s', id: 'sw-limit', min: 1, max: MAX_TIME_LIMIT_S, step: 'any', value: SERVICE_DEFAULTS.time_limit_s, 'aria-describedby': 'sw-err-time_limit_s' });
  const noiseIn = el('input', { type: 'checkbox', name: 'noise', id: 'sw-noise', checked: SERVICE_DEFAULTS.noise });
  const axisRows = [0, 1, 2].map((i) => {
    const name = el('select', { name: `axis-${i}`, id: `sw-axis-${i}` }, el('option', { value: '' }, '—'), AXIS_NAMES.map((a) => el('option', { value: a }, a)));
    const values = el('input', { type: 'text', name: `values-${i}`, id: `sw-values-${i}`, placeholder: '0, 0.2, 0.5  or  5:20:5', style: 'width:16em', 'aria-describedby': `sw-err-axis-${i}` });
    return {
      name,
      values,
      row: el('div', { class: 'field', 'data-field': `axis-${i}`, style: 'margin:0' }, el('div', { class: 'toolbar', style: 'margin:0' }, el('label', { class: 'inline' }, `Axis ${i + 1} `, name), el('label', { class: 'inline' }, 'values ', values)), slot(`axis-${i}`)),
    };
  });
  // Any teams, by kind and count: the drone team, the study's SLAM robot and the explorer
  // to start with.
  const picker = teamPicker('sw', [[1, 1, 'slam'], [0, 1, 'slam'], [0, 1, 'explorer']]);
  const floor = floorFields('sw');
  const recording = recordingField('sw');
  const countIn = el('input', { type: 'number', name: 'count', id: 'sw-count', min: 1, value: 10, style: 'width:6em', 'aria-describedby': 'sw-err-count' });
  const seedIn = el('input', { type: 'text', name: 'seed_start', id: 'sw-seed-start', inputmode: 'numeric', placeholder: '0', autocomplete: 'off', style: 'width:7em', 'aria-describedby': 'sw-err-seed_start' });
  const tagsIn = el('input', { type: 'text', name: 'tags', id: 'sw-tags', placeholder: 'comma separated' });
  const deadlineIn = el('input', { type: 'number', name: 'deadline_s', id: 'sw-deadline', min: 1, step: 'any', placeholder: 'the time limit', style: 'width:8em', 'aria-describedby': 'sw-err-deadline_s', title: 'The deadline of the deadline view: the probability that everyone is reached within it (e.g. 3600 for the golden hour); at most the time limit' });
  const out = el('div', { class: 'small', role: 'status', id: 'sweep-preview' });
  const error = el('div', { class: 'form-error', role: 'alert', id: 'sweep-error' });
  listScenarios().then((list) => scenarioSel.replaceChildren(...list.map((s) => el('option', { value: s.name }, s.name)))).catch(() => {});

  const body = () => {
    const axes = {};
    for (const r of axisRows) if (r.name.value) axes[r.name.value] = parseAxis(r.values.value);
    const base = { time_limit_s: Number(limitIn.value), noise: noiseIn.checked };
    if (recording.value() !== null) base.frame_rate_hz = recording.value();
    const generatedAxes = Object.keys(axes).some((a) => a.startsWith('generator.'));
    const made = floor.value();
    if (made) {
      // The floor from the form: generated, with its layouts (an axis may vary it further).
      base.generator = made.generator;
      if (made.layouts && !Object.keys(axes).some((a) => a.startsWith('layouts.'))) base.layouts = made.layouts;
    } else if (!Object.keys(axes).some((a) => a === 'scenario' || a.startsWith('generator.'))) base.scenario = scenarioSel.value;
    else if (generatedAxes) base.generator = {};
    const tags = tagsIn.value.split(',').map((t) => t.trim()).filter(Boolean);
    const reference = picker.reference();
    const deadline = deadlineIn.value.trim() ? { deadline_s: Number(deadlineIn.value) } : {};
    return { base, axes, teams: picker.teams(), ...(reference ? { reference } : {}), ...deadline, count: Number(countIn.value), ...(seedIn.value.trim() ? { seed_start: Number(seedIn.value.trim()) } : {}), ...(tags.length ? { tags } : {}) };
  };
  const controlOf = { scenario: scenarioSel, time_limit_s: limitIn, deadline_s: deadlineIn, count: countIn, seed_start: seedIn, tags: tagsIn, teams: picker.node.querySelector('select'), reference: picker.node.querySelector('#sw-reference'), noise: noiseIn, floor: floor.controls.kind, frame_rate_hz: recording.input, generator: floor.controls.side, layouts: floor.controls.layouts };
  axisRows.forEach((r, i) => { controlOf[`axis-${i}`] = r.values; });
  const LABELS = { scenario: 'Scenario', time_limit_s: 'Time limit', deadline_s: 'The deadline', noise: 'Noise', count: 'Seeds', teams: 'Teams', reference: 'The reference team', tags: 'Tags', generator: 'The generated floor', layouts: 'Layouts', frame_rate_hz: 'The frame rate' };
  const clear = () => {
    error.textContent = '';
    for (const e of Object.values(errs)) e.textContent = '';
    recording.clear();
    for (const c of form.querySelectorAll('[aria-invalid]')) c.removeAttribute('aria-invalid');
  };
  const mark = (name, message) => {
    slot(name).textContent = message;
    const c = controlOf[name];
    if (c) {
      c.setAttribute('aria-invalid', 'true');
      c.focus();
    }
  };
  /** The form field (slot name) an API field path belongs to, and the label to say. */
  const fieldOf = (path) => {
    const p = String(path || '');
    const ax = /^axes\.(.+)$/.exec(p);
    if (ax) {
      const i = axisRows.findIndex((r) => r.name.value && (ax[1] === r.name.value || ax[1].startsWith(`${r.name.value}.`) || ax[1].startsWith(`${r.name.value}[`)));
      if (i >= 0) return [`axis-${i}`, `The values of axis ${i + 1} (${axisRows[i].name.value})`];
    }
    const head = p.replace(/^base\./, '').split(/[.[]/)[0];
    if (head === 'seed_start') return ['seed_start', 'First seed'];
    if (['seeds', 'count', 'max_count'].includes(head)) return ['count', 'Seeds'];
    if (head === 'teams') return ['teams', 'Teams'];
    if (head === 'reference') return ['reference', 'The reference team'];
    if (head === 'generator') return ['generator', 'The generated floor'];
    if (head === 'layouts') return ['layouts', 'Layouts'];
    if (LABELS[head] && p !== 'base') return [head, LABELS[head]];
    return [null, null];
  };
  const fail = (e) => {
    // Over the recording budget: the rate that fits, offered.
    if (e instanceof ApiError && /frame_rate_hz$/.test(String(e.field || '')) && recording.offer(e.message)) return;
    const [name, label] = e instanceof ApiError ? fieldOf(e.field) : [null, null];
    if (name) mark(name, plainMessage(e.message, label));
    else error.textContent = e instanceof ApiError && e.field ? plainMessage(e.message, `The field ${e.field}`) : e.message;
  };
  /** The form's own checks: true when something was wrong (and said so). */
  const checkTyped = () => {
    const problems = [
      ['time_limit_s', numberError(limitIn.value, 'Time limit', { min: 0, max: MAX_TIME_LIMIT_S, unit: 's' })],
      ['deadline_s', deadlineIn.value.trim() === '' ? null : numberError(deadlineIn.value, 'The deadline', { min: 0, max: Number(limitIn.value) || MAX_TIME_LIMIT_S, unit: 's' })],
      ['count', wholeNumberError(countIn.value, 'Seeds', { min: 1, max: 100000 })],
      ['seed_start', wholeNumberError(seedIn.value, 'First seed', { optional: true, max: 2 ** 53 })],
      ['teams', picker.duplicates() ? 'Teams: two rows are the same team; change or remove one.' : null],
      ['floor', floor.value() && floor.value().problem ? floor.value().problem[1] : null],
      ...axisRows.map((r, i) => [`axis-${i}`, r.name.value && !r.values.value.trim() ? `Axis ${i + 1} (${r.name.value}) needs values: a list such as 0, 0.5 or a range from:to:step.` : null]),
    ].filter(([, m]) => m);
    problems.reverse().forEach(([name, m]) => mark(name, m));
    return problems.length > 0;
  };
  const previewBtn = el('button', {
    type: 'button',
    id: 'sweep-preview-btn',
    onclick: async () => {
      clear();
      if (checkTyped()) return;
      try {
        const p = await post('/api/sweeps/preview', body());
        out.replaceChildren(
          el('p', {}, `${p.point_count} points × ${p.request.teams.length} teams × ${p.request.seeds.length} seeds = `, el('strong', { id: 'preview-count' }, `${p.mission_count} missions`)),
          el('ul', {}, p.examples.map((x) => el('li', {}, `#${x.index}: ${Object.entries(x.values).map(([k, v]) => `${k} = ${show(v)}`).join(', ') || 'the base'} (${x.scenario})`))),
        );
      } catch (e) {
        fail(e);
      }
    },
  }, 'Preview');
  const launchBtn = el('button', {
    type: 'submit',
    class: 'primary',
    id: 'sweep-launch',
  }, 'Launch sweep');
  const form = el('form', {
    class: 'panel stack',
    novalidate: true,
    onsubmit: async (ev) => {
      ev.preventDefault();
      clear();
      if (checkTyped()) return;
      try {
        const s = await post('/api/sweeps', body());
        location.hash = `#/sweeps/${s.id}`;
      } catch (e) {
        fail(e);
      }
    },
  },
  el('h1', {}, 'Launch a sweep'),
  el('p', { class: 'small muted' }, 'A base mission, up to three axes to vary (a list such as 0, 0.2, 0.5 or a range from:to:step), teams and seeds. Every grid point runs every team on the same seeds (and layouts). The defaults are the service’s, as on the mission form, so the runs pool with single missions of the same protocol. A generated floor with several layouts gives each point one verdict over its layouts, paired by layout and seed.'),
  el('div', { class: 'toolbar', style: 'align-items:flex-start' },
    el('div', { class: 'field', style: 'margin:0' }, el('label', { class: 'inline' }, 'Scenario ', scenarioSel), slot('scenario')),
    el('div', { class: 'field', style: 'margin:0' }, el('label', { class: 'inline' }, 'Time limit, s ', limitIn), slot('time_limit_s')),
    el('div', { class: 'field', style: 'margin:0' }, el('label', { class: 'inline' }, 'Deadline, s ', deadlineIn), slot('deadline_s')),
    el('div', { class: 'field', style: 'margin:0' }, el('label', { class: 'inline' }, noiseIn, ' sensor noise'), slot('noise')),
    recording.node),
  el('div', { class: 'stack', style: 'gap:4px' }, floor.node, slot('floor'), slot('generator'), slot('layouts')),
  axisRows.map((r) => r.row),
  el('div', { class: 'toolbar', style: 'align-items:flex-start' },
    el('div', { class: 'field', style: 'margin:0' }, el('div', { class: 'label' }, 'Teams (each compared with the reference; a ratio divides the drone team’s time by the ground team’s)'), picker.node, slot('teams'), slot('reference')),
    el('div', { class: 'field', style: 'margin:0' }, el('label', { class: 'inline' }, 'Seeds ', countIn), slot('count')),
    el('div', { class: 'field', style: 'margin:0' }, el('label', { class: 'inline', title: 'The seeds run are this one and the next ones' }, 'First seed ', seedIn), slot('seed_start')),
    el('div', { class: 'field', style: 'margin:0' }, el('label', { class: 'inline' }, 'Tags ', tagsIn), slot('tags'))),
  el('div', { class: 'toolbar' }, previewBtn, launchBtn),
  error,
  out,
  );
  root.append(form);
}
