// The verdict first: what a comparison (a Compare group, a batch's group, a sweep point)
// says, in one place, before its figures.
//
// - The service's `verdict` (one sentence, or null) as `[data-verdict]`, and each of its
//   `warnings` (`{code, message}`) as `[data-warning=CODE]`; `paired` (when present) as a
//   small labelled table (`[data-paired]`, a `[data-row]` per figure). These fields come from the service; when it does not send them, nothing
//   claims to be the service's.
// - The dashboard's own reading of the RMST ratio from the existing fields, honest about
//   bounds: a team with runs (`n` > 0) and no success never rescued everyone, so its
//   restricted mean time is the time limit and its true mean time is at least that. The
//   ratio is then a bound — "at most 0.10", the drone team "≥ 9.6× faster" — drawn and
//   labelled as one (`[data-bound=upper|lower|both]`). Intervals of zero width are named
//   (`[data-note=no_variation]`).

import { el, fmtN, fmtPct, fmtS } from './util.js';

/**
 * Which RMSTs of a group are bounds: `{uav, slam}` each true when that side has runs and
 * no success (so its RMST is the limit, a lower bound of its mean time).
 * @param {{teams: Object<string, ?{n: number, succeeded: number}>}} g
 */
export function censored(g) {
  const side = (t) => !!(t && t.n > 0 && t.succeeded === 0);
  return { uav: side(g.teams.uav_ugv), slam: side(g.teams.slam_ugv) };
}

/**
 * The RMST ratio (the drone team's ÷ the ground team's) as the reader should take it: `{kind, ratio, text, short}`.
 * `kind`: `value` (both teams rescued everyone at least once), `upper` (the ground team
 * never did: the ratio is at most this), `lower` (the drone team never did: at least
 * this), `both` (neither did: no ratio can be read), or null without a ratio.
 */
export function ratioReading(g, labels = { uav: 'the drone-assisted team', slam: 'the ground team' }) {
  const r = g.rmst;
  if (!r || !Number.isFinite(r.ratio)) return null;
  const c = censored(g);
  const x = r.ratio;
  if (c.uav && c.slam) {
    return { kind: 'both', ratio: x, short: 'no ratio', text: `Neither team rescued every victim within the time limit in any run: both times are the limit, so the ratio (${fmtN(x)}) says nothing. Try a longer time limit.` };
  }
  if (c.slam) {
    const faster = x > 0 ? 1 / x : Infinity;
    return { kind: 'upper', ratio: x, short: `≤ ${fmtN(x)}`, text: `The ratio of the times to full rescue (${labels.uav} ÷ ${labels.slam}) is at most ${fmtN(x)}: ${labels.slam} never rescued everyone within the limit (its time is at least the limit), so ${labels.uav} is ≥ ${fmtN(faster, 1)}× faster — a bound, not an estimate.` };
  }
  if (c.uav) {
    return { kind: 'lower', ratio: x, short: `≥ ${fmtN(x)}`, text: `The ratio of the times to full rescue (${labels.uav} ÷ ${labels.slam}) is at least ${fmtN(x)}: ${labels.uav} never rescued everyone within the limit (its time is at least the limit), so ${labels.slam} is ≥ ${fmtN(x, 1)}× faster — a bound, not an estimate.` };
  }
  return { kind: 'value', ratio: x, short: fmtN(x), text: null };
}

/** Notes the dashboard can make from the numbers it has (not the service's warnings). */
export function dashboardNotes(g) {
  const notes = [];
  const zero = (ci) => Array.isArray(ci) && ci.length === 2 && Math.abs(ci[1] - ci[0]) < 1e-9;
  const noiseOff = g.protocol && g.protocol.noise === false;
  for (const [side, label] of [['uav_ugv', 'the drone-assisted team'], ['slam_ugv', 'the ground team']]) {
    const t = g.teams[side];
    // A team that never finished is at the limit in every run: the bound says so already.
    if (t && t.n > 1 && t.succeeded > 0 && zero(t.rmst_ci95)) notes.push(['no_variation', `Every run of ${label} took the same time (${fmtS(t.rmst)}), so its interval has zero width: the runs do not vary${noiseOff ? ' (sensor noise is off)' : ''}, and more seeds add nothing.`]);
  }
  return notes;
}

/**
 * The verdict block of a comparison: the service's verdict and warnings when present,
 * then the dashboard's bound-aware reading of the ratio and its notes.
 * @param {object} g a normalised group (compare.js `normGroup`) or a sweep point shaped alike
 * @param {{labels?: object, headline?: ?string, limit?: ?number}} opts  limit: the time limit, s
 *   (default the group's protocol's), to tell a restriction from the latest finish
 */
export function verdictBlock(g, opts = {}) {
  const reading = ratioReading(g, opts.labels);
  const warnings = Array.isArray(g.warnings) ? g.warnings : [];
  const notes = dashboardNotes(g);
  const box = el('div', { class: 'verdict-box' });
  if (typeof g.verdict === 'string' && g.verdict) {
    box.append(el('p', { class: 'verdict', 'data-verdict': '' }, g.verdict));
  }
  if (warnings.length) {
    box.append(el('ul', { class: 'warnings' }, warnings.map((w) => el('li', { 'data-warning': w.code || 'warning' }, el('strong', {}, '⚠ '), w.message || w.code))));
  }
  if (reading && reading.kind !== 'value') {
    box.append(el('p', { class: 'ratio-bound', 'data-bound': reading.kind, 'data-ratio': reading.ratio }, el('span', { class: 'bound-tag' }, reading.kind === 'both' ? 'no ratio' : 'bound'), ' ', reading.text));
  } else if (opts.headline) {
    box.append(el('p', { class: 'headline' }, opts.headline));
  }
  if (notes.length) box.append(el('ul', { class: 'notes' }, notes.map(([code, text]) => el('li', { 'data-note': code }, text))));
  if (g.paired && typeof g.paired === 'object') box.append(pairedList(g.paired, opts.limit ?? (g.protocol ? g.protocol.time_limit_s : null)));
  return box.childElementCount ? box : null;
}

/**
 * The service's paired statistics (`Paired` in openapi.yaml) as a small labelled table:
 * pairs and layouts, who rescued everyone first, the mean restricted times, their
 * difference and ratio with the layout-bootstrap intervals, and the per-layout ratios.
 * Each row is `[data-row=NAME]` with its number in `data-value`; rows whose fields the
 * service did not send are left out.
 */
function pairedList(p, limit = null) {
  const num = (x) => typeof x === 'number' && Number.isFinite(x);
  const ci = (c, f) => (Array.isArray(c) && c.length === 2 && c.every(num) ? ` (95 % CI ${f(c[0])} to ${f(c[1])})` : '');
  const rows = [];
  const row = (name, label, value, text) => rows.push(el('tr', { 'data-row': name, 'data-value': num(value) ? value : '' }, el('th', {}, label), el('td', {}, text)));
  if (num(p.pairs)) row('pairs', 'Pairs', p.pairs, `${p.pairs} pair${p.pairs === 1 ? '' : 's'} (same layout and seed)${num(p.layouts) ? ` on ${p.layouts} layout${p.layouts === 1 ? '' : 's'}` : ''}`);
  if (num(p.drone_win_rate)) {
    const counts = [num(p.drone_first) && `drone team ${p.drone_first}`, num(p.ground_first) && `ground team ${p.ground_first}`, num(p.ties) && `ties ${p.ties}`].filter(Boolean).join(', ');
    row('first', 'Rescued everyone first', p.drone_win_rate, `the drone team in ${fmtPct(p.drone_win_rate)} of pairs${ci(p.drone_win_rate_ci95, fmtPct)}${counts ? `: ${counts}` : ''}`);
  }
  // τ is the time limit when a run stopped there; when every run rescued everyone it is
  // only the latest finish, and nothing was restricted: say which.
  const tauText = !num(p.tau_s) ? '' : num(limit) && p.tau_s < limit - 1e-9 ? ` (every run rescued everyone, the last by ${fmtN(p.tau_s, 0)} s: no time cut at the ${fmtN(limit, 0)} s limit)` : ` (restricted to ${num(limit) ? 'the time limit, ' : ''}${fmtN(p.tau_s, 0)} s)`;
  if (num(p.drone_mean_s) && num(p.ground_mean_s)) row('means', `Mean time to full rescue${tauText}`, p.drone_mean_s - p.ground_mean_s, `drone team ${fmtS(p.drone_mean_s)}, ground team ${p.ground_never_done ? '≥ ' : ''}${fmtS(p.ground_mean_s)}`);
  if (num(p.difference_s)) row('difference', 'Difference, drone − ground', p.difference_s, `${p.difference_s > 0 ? '+' : ''}${fmtS(p.difference_s)}${ci(p.difference_ci95, fmtS)}${p.difference_s < 0 ? ': the drone team sooner' : p.difference_s > 0 ? ': the ground team sooner' : ''}`);
  if (num(p.ratio)) row('ratio', 'Ratio, drone ÷ ground', p.ratio, `${p.ground_never_done ? 'at most ' : ''}${fmtN(p.ratio)}${ci(p.ratio_ci95, fmtN)}${p.ground_never_done ? ' — a bound: the ground team never rescued everyone' : ''}`);
  const q = p.layout_ratios;
  if (q && num(q.median)) row('layout_ratios', 'Per-layout ratios', q.median, `median ${fmtN(q.median)}, quartiles ${fmtN(q.q1)} to ${fmtN(q.q3)}`);
  return el('div', { class: 'paired small', 'data-paired': '' }, el('strong', {}, 'Paired runs'), el('table', { class: 'paired-table' }, el('tbody', {}, rows)));
}
