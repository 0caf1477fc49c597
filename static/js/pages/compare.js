// Compare page: per scenario content × version × protocol (every option that changes
// behaviour), the two teams side by side — the rescue curves (fraction of victims, and of
// runs with every victim, reached by time t, Kaplan–Meier with 95 % bands: failed runs
// count), the restricted mean time to full rescue with its CI, A12, success rate, the
// mission-time distribution of the successful runs (box + strip plot), mean search vs
// rescue time, and the ratio of the drone team's mean mission time to the ground team's
// over the successful runs. Every text names the teams by what they are (their labels).
// Numbers come from GET /api/comparisons (computed by the service); the individual times
// of the strip plot from GET /api/missions (the runs of each group's protocol).
// With `?batch=ID` it follows that batch's progress and refreshes until it is done.
// The service compares a drone team with a ground team: a group holds one composition of
// each kind, named in its protocol (`protocol.uav_ugv.team`, e.g. `2uav_2ugv`, and
// `protocol.slam_ugv.team`, e.g. `slam_2ugv`); the answer's fields keep the study's names
// (`uav_ugv` the drone side, `slam_ugv` the ground side) and the cards name the
// compositions.

import { el, fmtN, fmtPct, fmtS, query, shortId, COLORS, DETECTOR_LABEL } from '../util.js';
import { ApiError, get, listAll, listScenarios } from '../api.js';
import { curveChart, distributionChart, lineBandChart, ratioChart, setChartWidth, stackedBars } from '../charts.js';
import { isDroneTeam, isExplorerTeam, parseTeam, teamKey, teamLabel } from '../teams.js';
import { censored, ratioReading, verdictBlock } from '../verdict.js';

const TEAMS = ['uav_ugv', 'slam_ugv'];
const REFRESH_MS = 2000;

const num = (v) => (Number.isFinite(v) ? v : null);

const ci = (iv, f) => (iv ? ` [${f(iv[0])}, ${f(iv[1])}]` : '');

/** A batch over team compositions: every team side by side on one scenario, each against
 * the first listed (`team_sizes` of GET /api/batches/{id}). */
export function teamSizesTable(g) {
  const never = (t) => t && t.n > 0 && t.success_rate === 0;
  const ref = g.teams.find((t) => t.team === g.reference);
  const rows = g.teams.map((t) => {
    const vs = t.rmst_vs_reference;
    // A team that never rescued everyone has the limit as its time: its ratio is a bound.
    const mark = never(t) && never(ref) ? '? ' : never(t) ? '≥ ' : never(ref) ? '≤ ' : '';
    return el(
      'tr',
      { 'data-team': t.team },
      el('th', { scope: 'row' }, teamLabel(t.team)),
      el('td', {}, String(t.n)),
      el('td', {}, `${fmtPct(t.success_rate)}${ci(t.success_ci95, fmtPct)}`),
      el('td', {}, never(t) ? `≥ ${fmtS(t.rmst_s)} (the limit)` : `${fmtS(t.rmst_s)}${ci(t.rmst_ci95, (v) => fmtS(v))}`),
      el('td', { 'data-bound': mark ? mark.trim() : null }, t.team === g.reference ? 'reference' : vs ? (mark ? `${mark}${fmtN(vs.ratio)} (a bound)` : `${fmtN(vs.ratio)}${ci(vs.ratio_ci95, (v) => fmtN(v))}`) : '—'),
      el('td', {}, fmtS(t.mean_robot_seconds, 0)),
      el('td', {}, fmtN(t.mean_duplicate_visits)),
    );
  });
  return el(
    'table',
    { class: 'team-sizes', 'data-scenario': g.scenario },
    el('caption', {}, `Team sizes on ${g.scenario}: every team against ${teamLabel(g.reference)} (RMST ratio < 1: sooner; failed runs count)`),
    el(
      'thead',
      {},
      el('tr', {}, ...['team', 'runs', 'success (95 % CI)', 'RMST (95 % CI)', `RMST ÷ ${teamLabel(g.reference)}`, 'robot-s', 'duplicate visits'].map((h) => el('th', { scope: 'col' }, h))),
    ),
    el('tbody', {}, ...rows),
  );
}

/** The side of a comparison a team's runs count on: `uav_ugv` (drones) or `slam_ugv`. */
export function sideOf(team) {
  return isDroneTeam(team) ? 'uav_ugv' : 'slam_ugv';
}

/** The composition on a group's side (`uav_ugv` or `slam_ugv`): its protocol names it. */
export function compositionOf(g, side) {
  const own = g.protocol && g.protocol[side];
  return teamKey((own && own.team) || side);
}

/** A CI as [lo, hi] from either an interval or a half-width around `mean`. */
export function interval(ci, mean) {
  if (Array.isArray(ci) && ci.length === 2 && ci.every(Number.isFinite)) return ci;
  if (Number.isFinite(ci) && Number.isFinite(mean)) return [mean - ci, mean + ci];
  return null;
}

/**
 * One team's figures, from either the nested form (`mission_time_s: {n, mean, median,
 * std, ci95}`, `successes`) or the flat one (`mean_s`, `median_s`, `std_s`, `ci95`,
 * `succeeded`, `mean_search_s`, `mean_rescue_s`).
 */
export function normTeam(t) {
  if (!t) return null;
  const mt = typeof t.mission_time_s === 'object' && t.mission_time_s ? t.mission_time_s : {};
  const st = typeof t.search_time_s === 'object' && t.search_time_s ? t.search_time_s : {};
  const rt = typeof t.rescue_time_s === 'object' && t.rescue_time_s ? t.rescue_time_s : {};
  const mean = num(t.mean_s ?? mt.mean);
  const n = num(t.n) ?? 0;
  const succeeded = num(t.succeeded ?? t.successes) ?? 0;
  return {
    n,
    succeeded,
    success_rate: num(t.success_rate) ?? (n ? succeeded / n : null),
    mean,
    median: num(t.median_s ?? mt.median),
    std: num(t.std_s ?? mt.std),
    ci95: interval(t.ci95 ?? t.ci95_s ?? mt.ci95, mean),
    search: num(t.mean_search_s ?? st.mean),
    rescue: num(t.mean_rescue_s ?? rt.mean),
    rmst: num(t.rmst_s),
    rmst_ci95: interval(t.rmst_ci95, num(t.rmst_s)),
    victims_curve: Array.isArray(t.victims_curve) ? t.victims_curve : [],
    runs_curve: Array.isArray(t.runs_curve) ? t.runs_curve : [],
  };
}

/** The base and family of a layout's name (`scenario-1.L0a1b2c3d.4`), or null. */
export function layoutFamily(name) {
  const m = /^(.+)\.(L[0-9a-fA-F]{8})\.(\d+)$/.exec(String(name || ''));
  return m ? { base: m[1], family: m[2], index: Number(m[3]) } : null;
}

/** Whether a finished mission belongs to a comparison group: its scenario content,
 * version, the shared options and its own team's options (as the service groups). */
export function memberOf(g, m) {
  const r = m.result;
  const o = r && r.options;
  const p = g.protocol;
  if (!o || !p) return false;
  // A layout's run (`{base}.L{8 hex}.{i}`) belongs to its base's group of that family.
  const fam = layoutFamily(r.scenario);
  const content = fam ? fam.base === g.scenario && fam.family === g.scenario_hash : r.scenario === g.scenario && (r.scenario_hash || '') === (g.scenario_hash || '');
  if (!content || (r.version || '') !== (g.version || '')) return false;
  const same = (a, b) => JSON.stringify(a ?? null) === JSON.stringify(b ?? null);
  if (!['noise', 'time_limit_s', 'ugv_planner', 'visit_order', 'avoid_timeout_s'].every((k) => same(o[k], p[k]))) return false;
  const side = sideOf(r.team);
  if (!p[side] || teamKey(r.team) !== compositionOf(g, side)) return false;
  if (side === 'uav_ugv') return ['detector', 'ugv_start', 'radio'].every((k) => same(o[k], p.uav_ugv[k])) && (o.uav_flight || 'reference') === (p.uav_ugv.uav_flight || 'reference');
  // Sharing sightings is read only by SLAM teams of several robots (as the service keys it).
  const c = parseTeam(r.team);
  const share = !!o.share_sightings || !c || c.ugvs === 1;
  if (p.slam_ugv.share_sightings !== undefined && share !== p.slam_ugv.share_sightings) return false;
  return ['spotting', 'approach_limit_m'].every((k) => same(o[k], p.slam_ugv[k]));
}

/** A group's protocol in words: what differs from the study's defaults is named. */
export function protocolText(g) {
  const p = g.protocol;
  if (!p) return `detector ${DETECTOR_LABEL[g.detector] || g.detector}`;
  const parts = [];
  const teams = ['uav_ugv', 'slam_ugv'].map((side) => compositionOf(g, side));
  if (teams[0] !== 'uav_ugv' || teams[1] !== 'slam_ugv') parts.push(`${teams[0]} vs ${teams[1]}`);
  if (p.uav_ugv) parts.push(`detector ${DETECTOR_LABEL[p.uav_ugv.detector] || p.uav_ugv.detector}`, `UGV start ${p.uav_ugv.ugv_start}`);
  parts.push(`protocol ${p.name}`, `noise ${p.noise ? 'on' : 'off'}`, `limit ${fmtN(p.time_limit_s, 0)} s`);
  if (p.uav_ugv && p.uav_ugv.radio) {
    const radio = p.uav_ugv.radio;
    if (radio.loss > 0) parts.push(`radio loss ${fmtPct(radio.loss)}`);
    if (radio.range_m !== null && radio.range_m !== undefined) parts.push(`radio range ${radio.range_m} m`);
  }
  return parts.join(' · ');
}

/** The options a comparison can be laid out along, and where a group's protocol holds each. */
export const ALONG = {
  ugv_planner: (p) => p.ugv_planner,
  visit_order: (p) => p.visit_order,
  avoid_timeout_s: (p) => p.avoid_timeout_s,
  noise: (p) => p.noise,
  time_limit_s: (p) => p.time_limit_s,
  detector: (p) => p.uav_ugv && p.uav_ugv.detector,
  ugv_start: (p) => p.uav_ugv && p.uav_ugv.ugv_start,
  'radio.loss': (p) => p.uav_ugv && p.uav_ugv.radio.loss,
  'radio.range_m': (p) => p.uav_ugv && p.uav_ugv.radio.range_m,
  'radio.latency_steps': (p) => p.uav_ugv && p.uav_ugv.radio.latency_steps,
  spotting: (p) => p.slam_ugv && p.slam_ugv.spotting,
  approach_limit_m: (p) => p.slam_ugv && p.slam_ugv.approach_limit_m,
};

/**
 * Groups that differ in `along` only (same scenario content, version and every other
 * option), as families `{key, values: [{value, group}]}` of at least two values, each
 * sorted by value. A team's options only it reads are compared where it ran.
 */
export function families(groups, along) {
  const read = ALONG[along];
  if (!read) return [];
  const rest = (g) => {
    const p = JSON.parse(JSON.stringify(g.protocol || {}));
    delete p.name;
    const [head, tail] = along.split('.');
    for (const holder of [p, p.uav_ugv, p.slam_ugv, p.drone, p.ground]) {
      if (!holder) continue;
      if (tail && holder[head]) delete holder[head][tail];
      else delete holder[head];
    }
    return JSON.stringify([g.scenario, g.scenario_hash, g.version, p]);
  };
  const byKey = new Map();
  for (const g of groups) {
    if (!g.protocol) continue;
    const value = read(g.protocol);
    if (value === undefined) continue;
    const k = rest(g);
    if (!byKey.has(k)) byKey.set(k, []);
    byKey.get(k).push({ value, group: g });
  }
  const order = (a, b) => (Number.isFinite(a.value) && Number.isFinite(b.value) ? a.value - b.value : String(a.value).localeCompare(String(b.value)));
  return [...byKey.entries()]
    .map(([key, values]) => ({ key, values: values.sort(order) }))
    .filter((f) => new Set(f.values.map((v) => JSON.stringify(v.value))).size >= 2);
}

function familyCard(along, f) {
  const g0 = f.values[0].group;
  const xs = f.values.map((v) => (v.value === null ? 'none' : v.value));
  const series = TEAMS.filter((t) => f.values.some((v) => v.group.teams[t] && v.group.teams[t].n > 0)).map((team) => ({
    key: team,
    label: teamLabel(compositionOf(g0, team)),
    color: COLORS[team],
    points: f.values.map((v) => ({ value: v.group.teams[team] ? v.group.teams[team].rmst : null, ci95: v.group.teams[team] ? v.group.teams[team].rmst_ci95 : null })),
  }));
  return el(
    'section',
    { class: 'panel cmp-family', 'data-along': along, 'data-scenario': g0.scenario },
    el('h2', {}, `${g0.scenario} · along ${along}`),
    el('p', { class: 'small muted' }, `Everything else as in: ${protocolText(g0)}`),
    el('div', { class: 'table-wrap' }, el('table', { class: 'data' },
      el('thead', {}, el('tr', {}, el('th', {}, along), TEAMS.map((t) => [el('th', {}, `${teamLabel(compositionOf(g0, t))} success`), el('th', {}, `${teamLabel(compositionOf(g0, t))} RMST`)]), el('th', {}, 'RMST ratio, drone team ÷ ground team'), el('th', {}, 'A12'))),
      el('tbody', {}, f.values.map((v) => el('tr', { 'data-value': JSON.stringify(v.value) },
        el('td', {}, v.value === null ? 'none' : String(v.value)),
        TEAMS.map((t) => {
          const x = v.group.teams[t];
          return [el('td', {}, x && x.n ? `${x.succeeded}/${x.n} (${fmtPct(x.success_rate)})` : '–'), el('td', { class: `rmst-${t}` }, x ? fmtS(x.rmst) : '–')];
        }),
        el('td', {}, ratioCell(v.group)),
        el('td', {}, v.group.a12 ? fmtN(v.group.a12.a12, 3) : '–'),
      ))),
    )),
    series.length ? lineBandChart(series, xs, { xLabel: along, yLabel: 'RMST to full rescue, s (failures counted)', yTitle: 'RMST, s' }) : null,
  );
}

/** The RMST ratio in a table cell: the estimate with its CI, or the bound it is. */
export function ratioCell(g) {
  const r = ratioReading(g);
  if (!r) return '–';
  if (r.kind !== 'value') return el('span', { 'data-bound': r.kind, title: r.text }, r.kind === 'both' ? 'none (both at the limit)' : `${r.short} (bound)`);
  return `${fmtN(g.rmst.ratio, 3)} [${fmtN(g.rmst.ratio_ci95[0])}, ${fmtN(g.rmst.ratio_ci95[1])}]`;
}

/** Normalise one scenario × detector group of the comparisons answer. */
export function normGroup(g) {
  const c = g.comparison || g.teams || g;
  const pick = (team) => {
    if (Array.isArray(c)) return c.find((t) => t.team === team);
    return c[team];
  };
  const r = g.drone_vs_ground_ratio ?? g.uav_slam_ratio ?? g.ratio ?? c.uav_slam_ratio ?? null;
  let ratio = null;
  if (r && typeof r === 'object') {
    const v = num(r.ratio ?? r.value ?? r.mean);
    if (v !== null) ratio = { value: v, ci95: interval(r.ci95, v) };
  } else if (Number.isFinite(r)) {
    ratio = { value: r, ci95: interval(g.ratio_ci95, r) };
  }
  return {
    scenario: g.scenario,
    scenario_hash: g.scenario_hash || '',
    version: g.version || '',
    detector: g.detector || 'frame',
    protocol: g.protocol || null,
    teams: Object.fromEntries(TEAMS.map((t) => [t, normTeam(pick(t))])),
    ratio,
    rmst: g.drone_vs_ground_rmst || g.uav_slam_rmst || null,
    a12: g.drone_sooner_a12 || g.uav_sooner_a12 || null,
    // The service's reading (absent until it sends them): a sentence, warnings, paired stats.
    verdict: typeof g.verdict === 'string' ? g.verdict : null,
    warnings: Array.isArray(g.warnings) ? g.warnings : null,
    paired: g.paired && typeof g.paired === 'object' ? g.paired : null,
  };
}

function groupsOf(r) {
  const arr = Array.isArray(r) ? r : r.items || r.groups || r.comparisons || [];
  return arr.map(normGroup);
}

function outcomeText(counts) {
  const parts = Object.entries(counts || {}).sort((a, b) => b[1] - a[1]).map(([o, n]) => `${n} ${o}`);
  return parts.length ? parts.join(', ') : '–';
}

function teamCard(team, s, outcomes, composition = team) {
  const color = COLORS[team];
  const explores = isExplorerTeam(composition);
  const meanText = s && s.mean !== null ? fmtS(s.mean) : '–';
  // No run rescued everyone: the restricted mean is the limit, a lower bound of the time.
  const bound = !!(s && s.n > 0 && s.succeeded === 0);
  const rmstText = s && s.rmst !== null
    ? bound
      ? [`≥ ${fmtS(s.rmst)}`, el('span', { class: 'small block' }, 'never rescued everyone: the time limit')]
      : [fmtS(s.rmst), s.rmst_ci95 ? el('span', { class: 'small block' }, `95 % CI ${fmtN(s.rmst_ci95[0], 1)} – ${fmtN(s.rmst_ci95[1], 1)} s`) : '']
    : '–';
  const ciText = s && s.ci95 ? `95 % CI ${fmtN(s.ci95[0], 1)} – ${fmtN(s.ci95[1], 1)} s` : 'CI needs ≥ 2 successes';
  return el(
    'div',
    { class: 'cmp-team', style: `border-color:${color}`, 'data-bound': bound ? 'lower' : null, 'data-team': team, 'data-composition': composition, 'data-n': s ? s.n : 0, 'data-mean': s && s.mean !== null ? s.mean : '', 'data-rmst': s && s.rmst !== null ? s.rmst : '' },
    el('h3', {}, el('span', { class: 'team-dot', style: `background:${color}` }), composition === team ? teamLabel(team) : `${teamLabel(composition)} (${composition})`),
    el('div', { class: 'small muted' }, 'mean time to full rescue, every run (a run that did not rescue everyone counts as the time limit)'),
    el('div', { class: 'big rmst', 'aria-label': 'restricted mean time to full rescue' }, rmstText),
    el('div', { class: 'small muted' }, `mean of the successful runs only: ${meanText}; ${ciText}`),
    el(
      'dl',
      { class: 'kv small' },
      el('dt', {}, 'runs'),
      el('dd', { class: 'n' }, s ? String(s.n) : '0'),
      el('dt', {}, 'success'),
      el('dd', { class: 'success' }, s ? `${s.succeeded}/${s.n} (${fmtPct(s.success_rate)})` : '–'),
      el('dt', {}, 'outcomes'),
      el('dd', { class: 'outcomes' }, outcomeText(outcomes)),
      el('dt', {}, 'median'),
      el('dd', {}, fmtS(s && s.median)),
      el('dt', {}, 'std'),
      el('dd', {}, fmtS(s && s.std)),
      // An explorer searches and rescues at once: its "search" is its whole exploration
      // (often longer than the mission), not a phase before the rescue.
      explores ? el('dt', { title: 'The explorer breaks off exploring for each victim and may explore on after the last one is reached: this is its whole exploration, not a phase of the mission.' }, 'exploration (mean, not a phase)') : el('dt', {}, 'search phase (mean)'),
      el('dd', { class: 'search' }, fmtS(s && s.search)),
      explores ? null : el('dt', {}, 'rescue phase (mean)'),
      explores ? null : el('dd', {}, fmtS(s && s.rescue)),
    ),
  );
}

function ratioText(ratio, names) {
  const pair = `${names.uav} ÷ ${names.slam}`;
  if (!ratio) return `Mean mission time ratio (${pair}): needs at least one successful run of each team.`;
  const [lo, hi] = ratio.ci95 || [NaN, NaN];
  const ci = ratio.ci95 ? ` (95 % CI ${fmtN(lo)} – ${fmtN(hi)})` : ' (no CI: needs ≥ 2 successes per team)';
  let verdict = '';
  if (ratio.ci95) {
    if (hi < 1) verdict = `: ${names.uav} is faster.`;
    else if (lo > 1) verdict = `: ${names.slam} is faster.`;
    else verdict = ': no clear difference at this sample size.';
  }
  return `Mean mission time of the successful runs only, ${pair} = ${fmtN(ratio.value)}${ci}${verdict}`;
}

/** The RMST difference and ratio between the teams, failures counted (a bound when one
 * team never rescued everyone: then no "sooner" is claimed beyond the bound). */
function rmstText(rmst, g, names) {
  if (!rmst) return 'Restricted mean time to full rescue: needs runs of both teams.';
  const pair = `${names.uav} ÷ ${names.slam}`;
  const reading = g ? ratioReading(g, names) : null;
  if (reading && reading.kind !== 'value') return `Restricted mean time to full rescue, ${pair}: ${reading.short} (${reading.kind === 'both' ? 'both teams at the limit' : 'a bound'}; see above).`;
  const [lo, hi] = rmst.ratio_ci95;
  let verdict = ': no clear difference at this sample size.';
  if (hi < 1) verdict = `: ${names.uav} rescues everyone sooner.`;
  else if (lo > 1) verdict = `: ${names.slam} rescues everyone sooner.`;
  return `Restricted mean time to full rescue (every run counted), ${pair} = ${fmtN(rmst.ratio)} (95 % CI ${fmtN(lo)} – ${fmtN(hi)}); difference ${fmtN(rmst.difference, 1)} s${verdict}`;
}

function a12Text(e, names) {
  if (!e) return '';
  const ci = e.ci95 ? ` (95 % CI ${fmtN(e.ci95[0])} – ${fmtN(e.ci95[1])})` : '';
  return `A12 = ${fmtN(e.a12)}${ci}: the probability that a run of ${names.uav} rescues everyone sooner than a run of ${names.slam} (failed runs last; 0.5 = no difference).`;
}

/** The dashboard's one-line reading of a group whose ratio is an estimate. */
function headline(g, names) {
  const r = g.rmst;
  if (!r || !Array.isArray(r.ratio_ci95)) return null;
  const [lo, hi] = r.ratio_ci95;
  if (hi < 1) return `${names.uav} rescues everyone sooner: ${fmtN(r.ratio)}× the time of ${names.slam} (95 % CI ${fmtN(lo)} – ${fmtN(hi)}), every run counted.`;
  if (lo > 1) return `${names.slam} rescues everyone sooner: ${names.uav} takes ${fmtN(r.ratio)}× its time (95 % CI ${fmtN(lo)} – ${fmtN(hi)}), every run counted.`;
  return `No clear difference between ${names.uav} and ${names.slam} at this sample size (time ratio ${fmtN(r.ratio)}, 95 % CI ${fmtN(lo)} – ${fmtN(hi)}).`;
}

function groupCard(g, missions) {
  const members = missions.filter((m) => memberOf(g, m));
  const outcomes = new Map();
  for (const m of members) {
    const side = sideOf(m.result.team);
    const oc = outcomes.get(side) || {};
    oc[m.result.outcome] = (oc[m.result.outcome] || 0) + 1;
    outcomes.set(side, oc);
  }
  const timesOf = (team) => members.filter((m) => sideOf(m.result.team) === team && m.result.outcome === 'success' && Number.isFinite(m.result.mission_time_s)).map((m) => m.result.mission_time_s);
  // Chart labels name the compositions when they are not the study's own teams.
  const label = (team) => (compositionOf(g, team) === team ? undefined : teamLabel(compositionOf(g, team)));
  const rows = TEAMS.map((team) => ({ team, label: label(team), times: timesOf(team), mean: g.teams[team] && g.teams[team].mean, ci95: g.teams[team] && g.teams[team].ci95 }));
  const curves = TEAMS.filter((t) => g.teams[t] && g.teams[t].n > 0).map((team) => ({ team, label: label(team), victims: g.teams[team].victims_curve, runs: g.teams[team].runs_curve }));
  const limit = g.protocol ? g.protocol.time_limit_s : null;
  const oracle = g.detector === 'supervisor';
  const anySuccess = TEAMS.some((t) => g.teams[t] && g.teams[t].succeeded > 0);
  const anySearch = TEAMS.some((t) => g.teams[t] && (g.teams[t].search !== null || g.teams[t].rescue !== null));
  const names = { uav: teamLabel(compositionOf(g, 'uav_ugv')), slam: teamLabel(compositionOf(g, 'slam_ugv')) };
  const phased = TEAMS.filter((t) => !isExplorerTeam(compositionOf(g, t)));
  const reading = ratioReading(g, names);
  return el(
    'section',
    { class: 'panel cmp-group', 'data-scenario': g.scenario, 'data-detector': g.detector, 'data-protocol': g.protocol ? g.protocol.name : '', 'data-version': g.version },
    el('h2', {}, `${g.scenario} · ${protocolText(g)}`, oracle ? [' ', el('span', { class: 'oracle', title: 'reports true victim positions' }, 'ORACLE')] : null),
    verdictBlock(g, { labels: names, headline: headline(g, names) }),
    el('p', { class: 'small muted' }, `sim-core ${g.version || '?'} · scenario content ${g.scenario_hash ? g.scenario_hash.slice(0, 12) : 'unrecorded'}`),
    el(
      'div',
      { class: 'cmp-body' },
      el(
        'div',
        {},
        el('div', { class: 'cmp-teams' }, TEAMS.map((t) => teamCard(t, g.teams[t], outcomes.get(t), compositionOf(g, t)))),
        el('p', { class: 'rmst-ratio', 'data-ratio': g.rmst ? g.rmst.ratio : '' }, rmstText(g.rmst, g, names)),
        g.a12 ? el('p', { class: 'a12', 'data-a12': g.a12.a12 }, a12Text(g.a12, names)) : null,
        el('p', { class: 'ratio small', 'data-ratio': g.ratio ? g.ratio.value : '' }, ratioText(g.ratio, names)),
      ),
      el(
        'div',
        { class: 'cmp-charts' },
        el('h3', {}, 'Rescue curves: share of victims (solid) and of runs with every victim (dashed) reached by time t'),
        curves.length ? curveChart(curves, limit, { bound: censored(g) }) : null,
        el('h3', {}, 'Mission time of successful runs'),
        anySuccess
          ? distributionChart(rows)
          : el('p', { class: 'muted' }, 'No run has reached every victim yet, so there is no mission time to plot. Runs that time out may need a longer time limit.'),
        el('h3', {}, 'Search phase vs rescue phase (means)'),
        anySearch && phased.length
          ? stackedBars(phased.map((team) => ({ team, label: label(team), search: g.teams[team] && g.teams[team].search, rescue: g.teams[team] && g.teams[team].rescue })))
          : el('p', { class: 'muted' }, anySearch ? 'No team here has a search phase before its rescue.' : 'No run has finished its search phase yet.'),
        TEAMS.filter((t) => !phased.includes(t) && g.teams[t] && g.teams[t].n > 0).map((t) => el('p', { class: 'small muted', 'data-note': 'no_phases', 'data-team': t }, `${teamLabel(compositionOf(g, t))} searches and rescues at once (it breaks off exploring for each victim), so it has no search phase to draw: its mean exploration, ${fmtS(g.teams[t].search)}, is how long it explored, and may outlast its mission.`)),
        g.rmst && reading ? [el('h3', {}, `Ratio of the restricted mean times, ${names.uav} ÷ ${names.slam} (every run)`), ratioChart(g.rmst.ratio, reading.kind === 'value' ? g.rmst.ratio_ci95 : null, { bound: reading.kind, label: 'RMST ratio', sides: [names.uav, names.slam] })] : null,
        g.ratio ? [el('h3', {}, `Ratio of mean mission times, ${names.uav} ÷ ${names.slam} (successful runs)`), ratioChart(g.ratio.value, g.ratio.ci95, { sides: [names.uav, names.slam] })] : null,
      ),
    ),
  );
}

/** Mount the page. */
export function mount(root, { params }) {
  const f = { scenario: params.get('scenario') || '', detector: params.get('detector') || '', batch: params.get('batch') || '' };
  const along = params.get('along') || '';
  const alongSel = el('select', { id: 'cmp-along', name: 'along' }, el('option', { value: '' }, 'nothing (every group)'), Object.keys(ALONG).map((k) => el('option', { value: k, selected: k === along }, k)));
  const scenarioSel = el('select', { id: 'cmp-scenario', name: 'scenario' }, el('option', { value: '' }, 'all'), f.scenario ? el('option', { value: f.scenario, selected: true }, f.scenario) : null);
  const detectorSel = el('select', { id: 'cmp-detector', name: 'detector' }, el('option', { value: '' }, 'all'), Object.entries(DETECTOR_LABEL).map(([v, t]) => el('option', { value: v, selected: v === f.detector }, t)));
  const batchIn = el('input', { type: 'text', id: 'cmp-batch', name: 'batch', value: f.batch, placeholder: 'batch id', size: 14 });
  const csv = el('a', { class: 'btn', href: `/api/comparisons.csv${query(f)}`, download: 'comparisons.csv' }, 'Download CSV');
  const form = el(
    'form',
    { class: 'filters', 'aria-label': 'Filters' },
    el('div', { class: 'field' }, el('label', { for: 'cmp-scenario' }, 'Scenario'), scenarioSel),
    el('div', { class: 'field' }, el('label', { for: 'cmp-detector' }, 'Detector'), detectorSel),
    el('div', { class: 'field' }, el('label', { for: 'cmp-batch' }, 'Batch'), batchIn),
    el('div', { class: 'field' }, el('label', { for: 'cmp-along' }, 'Compare along'), alongSel),
    el('button', { type: 'submit' }, 'Apply'),
    csv,
  );
  const batchBox = el('div', { id: 'batch-progress', class: 'small', role: 'status' });
  const pooled = el(
    'details',
    { class: 'small muted', style: 'margin:0' },
    el('summary', {}, 'How runs are grouped and counted'),
    'Each group is one scenario content, one sim-core version and one protocol (every option that changes what a team does), so unlike runs are never pooled; ground-robot runs serve every drone detector they do not depend on. The restricted mean time and the rescue curves count every run, one that did not rescue everyone as not done by its time limit; mean mission times exist only for successful runs.',
  );
  const body = el('div', { class: 'cmp-grid', id: 'compare-body' }, el('p', { class: 'muted' }, 'Loading…'));
  // A batch over compositions: its team-size tables follow the verdicts and figures.
  const sizesBox = el('div', { id: 'team-sizes', class: 'stack' });
  root.append(el('h1', {}, 'Compare the teams'), el('section', { class: 'panel stack compact' }, form, batchBox, pooled), body, sizesBox);

  // The scenarios offered: the built-in and stored ones, and every scenario the history's
  // groups are on (generated floors, layouts' bases), as the comparisons name them.
  const known = new Set(f.scenario ? [f.scenario] : []);
  const offer = (names) => {
    for (const n of names) if (n) known.add(n);
    scenarioSel.replaceChildren(el('option', { value: '' }, 'all'), ...[...known].sort().map((n) => el('option', { value: n, selected: n === f.scenario }, n)));
  };
  listScenarios()
    .then((list) => offer(list.map((s) => s.name)))
    .catch(() => {});

  form.addEventListener('submit', (ev) => {
    ev.preventDefault();
    location.hash = `#/compare${query({ scenario: scenarioSel.value, detector: detectorSel.value, batch: batchIn.value.trim(), along: alongSel.value })}`;
  });

  let closed = false;
  let timer = 0;

  async function batchDone() {
    if (!f.batch) return true;
    try {
      const b = await get(`/api/batches/${encodeURIComponent(f.batch)}`);
      const ms = b.missions || [];
      const c = b.counts;
      const total = b.mission_count ?? ms.length;
      const done = c ? c.finished + c.failed + c.cancelled : ms.filter((m) => ['finished', 'failed', 'cancelled'].includes(m.status)).length;
      const running = c ? c.running : ms.filter((m) => m.status === 'running').length;
      batchBox.replaceChildren(
        `Batch ${shortId(f.batch)}: ${done} of ${total} missions finished${running ? `, ${running} running` : ''}. `,
        el('progress', { max: total || 1, value: done, style: 'max-width:300px', 'aria-label': `${done} of ${total} missions finished`, 'data-done': done, 'data-total': total }),
        ' ',
        el('a', { href: `#/missions${query({ batch: f.batch })}` }, 'its missions'),
      );
      const sizes = b.team_sizes || [];
      sizesBox.replaceChildren(...(sizes.length ? [el('section', { class: 'panel' }, ...sizes.map(teamSizesTable))] : []));
      return b.done ?? (total > 0 && done === total);
    } catch (e) {
      // A sweep's id: its page, not an API path, is where to read it.
      if (e instanceof ApiError && e.status === 404 && / is a sweep\b/.test(e.message)) {
        batchBox.replaceChildren(`${shortId(f.batch)} is a sweep, not a batch: `, el('a', { href: `#/sweeps/${encodeURIComponent(f.batch)}`, id: 'sweep-link' }, 'open its page'), ' (its grid, verdicts and charts). Its runs are compared below all the same.');
      } else {
        batchBox.textContent = `Batch ${f.batch}: ${e.message}`;
      }
      return true;
    }
  }

  let polls = 0;
  let missions = [];

  async function load() {
    const done = await batchDone();
    try {
      // While a batch runs, the (large) mission list behind the strip plot is re-read on
      // every fifth poll only; the comparison numbers on every poll.
      const refreshMissions = done || polls % 5 === 0;
      polls += 1;
      const [r, ms] = await Promise.all([
        get(`/api/comparisons${query(f)}`),
        refreshMissions
          // No scenario filter here: a layout's runs carry the layout's own name, and each
          // group keeps its own members (memberOf).
          ? listAll('/api/missions', { ...(f.detector && { detector: f.detector }), ...(f.batch && { batch: f.batch }), status: 'finished' })
          : Promise.resolve(missions),
      ]);
      missions = ms;
      if (closed) return;
      const groups = groupsOf(r).filter((g) => TEAMS.some((t) => g.teams[t] && g.teams[t].n > 0));
      offer(groups.map((g) => g.scenario));
      if (!groups.length) {
        body.replaceChildren(
          el(
            'div',
            { class: 'panel empty', id: 'compare-empty' },
            f.batch && !done
              ? 'The batch is still running: numbers appear here as its missions finish.'
              : [
                  'No finished missions for these filters yet. On the ',
                  el('a', { href: '#/launch' }, 'Launch'),
                  ' page choose team “both”, a number of repeats, and launch a batch; then come back here.',
                ],
          ),
        );
      } else {
        setChartWidth(window.innerWidth >= 1100 ? Math.min(760, body.clientWidth * 0.58) : body.clientWidth - 36);
        const fams = along ? families(groups, along) : [];
        const note = along && !fams.length
          ? el('div', { class: 'panel muted', id: 'along-empty' }, `No groups differ in ${along} alone: run the same protocol with two or more values of it (e.g. a sweep over ${along}).`)
          : null;
        body.replaceChildren(...fams.map((fam) => familyCard(along, fam)), ...(note ? [note] : []), ...groups.map((g) => groupCard(g, missions)));
      }
    } catch (e) {
      body.replaceChildren(el('div', { class: 'panel form-error' }, `Could not load the comparison: ${e.message}`));
    }
    if (!done && !closed) timer = setTimeout(load, REFRESH_MS);
  }
  load();

  return () => {
    closed = true;
    clearTimeout(timer);
  };
}
