// Small DOM, SVG and formatting helpers shared by every page. No dependencies.

/** Okabe–Ito colours: distinguishable with the common colour-vision deficiencies. */
export const COLORS = {
  uav_ugv: '#0072B2', // blue: the drone-assisted team
  slam_ugv: '#E69F00', // orange: the ground robot alone
  uav: '#56B4E9', // sky blue: the UAV in the arena view
  ugv: '#E69F00', // orange: the UGV in the arena view
  victim: '#009E73', // bluish green: an untagged victim (green shirt)
  tagged: '#D55E00', // vermillion: a victim the UAV has reported (red shirt)
  target: '#F0E442', // yellow: the UGV's current goal
  detour: '#CC79A7', // reddish purple: the UGV's detour point
  radio: '#F0E442',
};

/**
 * The service's defaults (openapi.yaml `MissionRequest`: `time_limit_s` 600, `noise`
 * true): the mission and sweep forms start from them, so their runs pool.
 */
/** The longest time limit the service accepts, s (6 h: a site-scale mission). */
export const MAX_TIME_LIMIT_S = 21600;

export const SERVICE_DEFAULTS = Object.freeze({ time_limit_s: 600, noise: true });

/** Human names of the teams and detectors, used in every select, legend and table. */
export const TEAM_LABEL = { uav_ugv: 'UAV + UGV', slam_ugv: 'SLAM UGV', explorer_ugv: 'Explorer UGV', uav_explorer_ugv: 'UAV + Explorer UGV' };
export const DETECTOR_LABEL = {
  frame: 'frame (all pixels)',
  center_pixel: 'centre pixel',
  supervisor: 'supervisor (oracle)',
};

/**
 * Create an element: `el('a', {href: '#/x', class: 'btn'}, 'text', child)`.
 * Attributes starting with `on` become listeners; `null`/`false` attributes are skipped.
 */
export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  setAttrs(node, attrs);
  append(node, children);
  return node;
}

const SVG_NS = 'http://www.w3.org/2000/svg';

/** Same as `el` for SVG elements. */
export function svg(tag, attrs = {}, ...children) {
  const node = document.createElementNS(SVG_NS, tag);
  setAttrs(node, attrs);
  append(node, children);
  return node;
}

function setAttrs(node, attrs) {
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === null || v === undefined || v === false) continue;
    if (k.startsWith('on') && typeof v === 'function') {
      node.addEventListener(k.slice(2), v);
    } else if (k === 'dataset') {
      Object.assign(node.dataset, v);
    } else {
      node.setAttribute(k, v === true ? '' : String(v));
    }
  }
}

function append(node, children) {
  for (const c of children.flat(Infinity)) {
    if (c === null || c === undefined || c === false) continue;
    node.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
}

/** Seconds with one decimal and a unit, or an en dash when absent. */
export function fmtS(v, digits = 1) {
  return Number.isFinite(v) ? `${v.toFixed(digits)} s` : '–';
}

/** A plain number, or an en dash. */
export function fmtN(v, digits = 2) {
  return Number.isFinite(v) ? v.toFixed(digits) : '–';
}

/** A fraction as a percentage. */
export function fmtPct(v) {
  return Number.isFinite(v) ? `${Math.round(v * 100)} %` : '–';
}

/** A timestamp (RFC 3339 string or epoch seconds) in the viewer's local time. */
export function fmtTime(v) {
  if (v === null || v === undefined) return '–';
  const d = typeof v === 'number' ? new Date(v * 1000) : new Date(v);
  if (Number.isNaN(d.getTime())) return String(v);
  const p = (n) => String(n).padStart(2, '0');
  return `${d.getFullYear()}-${p(d.getMonth() + 1)}-${p(d.getDate())} ${p(d.getHours())}:${p(d.getMinutes())}:${p(d.getSeconds())}`;
}

/**
 * The part of an id that tells it apart: its last eight hex digits. The service's ids are
 * UUIDv7, whose first 48 bits are the creation time, so missions made together (every
 * mission of a batch) share their first eight characters; the tail is random.
 */
export function shortId(id) {
  const hex = String(id ?? '').replace(/-/g, '');
  return hex.length > 8 ? hex.slice(-8) : hex;
}

/**
 * A short name a person can tell missions apart by: `batch 1a2b3c4d · UAV + UGV · seed 3`
 * for a batch's mission, `1a2b3c4d · UAV + UGV · seed 3` for a single one.
 * @param {object} m a mission of the API (`id`, `batch_id`, `team`, `seed`, `request`)
 * @param {(team: string) => string} teamLabel
 */
export function missionName(m, teamLabel, kind = 'batch') {
  const req = m.request || {};
  const team = req.team ?? m.team;
  const seed = req.seed ?? m.seed;
  const parts = [m.batch_id ? `${kind} ${shortId(m.batch_id)}` : shortId(m.id)];
  if (team !== undefined && team !== null) parts.push(teamLabel(team));
  if (seed !== undefined && seed !== null) parts.push(`seed ${seed}`);
  return parts.join(' · ');
}

/** Parse `#/page/arg?x=1` into {page, arg, params}. */
export function parseHash(hash) {
  const h = (hash || '').replace(/^#\/?/, '');
  const [path, query = ''] = h.split('?');
  const [page = '', ...rest] = path.split('/');
  return { page, arg: rest.join('/') || null, params: new URLSearchParams(query) };
}

/** A `?a=b` query string from an object, skipping empty values. */
export function query(obj) {
  const p = new URLSearchParams();
  for (const [k, v] of Object.entries(obj)) {
    if (v !== null && v !== undefined && v !== '') p.set(k, v);
  }
  const s = p.toString();
  return s ? `?${s}` : '';
}

/** Mean of finite numbers, NaN when there are none. */
export function mean(xs) {
  const f = xs.filter(Number.isFinite);
  return f.length ? f.reduce((a, b) => a + b, 0) / f.length : NaN;
}

/** Linear-interpolated quantile of a sorted array. */
export function quantile(sorted, q) {
  if (!sorted.length) return NaN;
  const pos = (sorted.length - 1) * q;
  const lo = Math.floor(pos);
  const hi = Math.ceil(pos);
  return sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo);
}

/**
 * A status pill; for a running mission, beside it, the simulated time so far of its time
 * limit as a thin secondary bar (the list does not know the victims reached until the
 * mission ends; the live view shows them).
 */
export function statusCell(m) {
  const status = m.status || 'unknown';
  const pill = el('span', { class: `pill status-${status}` }, status);
  if (status === 'running') {
    const p = m.progress || {};
    const frac = Number.isFinite(p.fraction) ? p.fraction : 0;
    const limit = m.request && m.request.time_limit_s;
    const words = Number.isFinite(p.sim_time_s) && limit ? `${p.sim_time_s.toFixed(0)} s of the ${limit} s limit` : `${Math.round(frac * 100)} % of the time limit`;
    return el(
      'span',
      { class: 'status-cell' },
      pill,
      el('progress', { class: 'secondary', max: 1, value: frac, 'aria-label': words, title: words }),
    );
  }
  return pill;
}

/**
 * A finished mission's victims reached and their total, from its result
 * (`{reached, total}`), or null without one.
 */
export function victimsReached(result) {
  const vs = (result && result.victims) || [];
  if (!vs.length) return null;
  const reached = vs.filter((v) => Number.isFinite(v.reached_at_s)).length;
  return { reached, total: vs.length };
}
