// Hand-drawn SVG charts for the Compare and Sweep pages. No chart library: the page must
// work offline and stay small, and the browser tests read the drawn values back from the
// SVG (`data-*` on paths, points and cells), which a canvas library would hide. Every
// chart takes plain numbers and returns an <svg> element whose viewBox scales to its
// container; colours are Okabe–Ito (safe for the common colour-vision deficiencies);
// legends are colour swatches in a band of their own above the plot, never over data;
// axes carry titles with units; line and step charts read out values on hover.

import { svg, quantile, COLORS, TEAM_LABEL } from './util.js';

// Width of the charts in user units = CSS pixels: set by the page from its layout so that
// text stays 12 px at every screen width.
let W = 640;
let LEFT = 96;
const RIGHT = 20;

/** Draw the next charts `width` CSS pixels wide (clamped to 300–1400). */
export function setChartWidth(width) {
  W = Math.max(300, Math.min(1400, Math.floor(width)));
  LEFT = W < 420 ? 78 : 96;
}

/** A legend band at (x, y): a swatch (line, dashed line or block) and a label per item. */
function legendRow(items, x, y) {
  const g = svg('g', { class: 'legend' });
  let cx = x;
  for (const it of items) {
    const sw = it.dash !== undefined
      ? svg('line', { x1: cx, x2: cx + 22, y1: y - 4, y2: y - 4, stroke: it.color, 'stroke-width': 2.5, 'stroke-dasharray': it.dash || null })
      : svg('rect', { x: cx, y: y - 10, width: 14, height: 10, fill: it.color, 'fill-opacity': it.opacity ?? 1, stroke: it.stroke || 'none' });
    const w = it.dash !== undefined ? 26 : 18;
    g.append(sw, svg('text', { x: cx + w, y }, it.label));
    cx += w + it.label.length * 7 + 14;
  }
  return g;
}

/**
 * Run `draw` with the left margin wide enough for the longest of `labels` (row labels of
 * box and bar charts, such as "2 UAVs + 2 UGVs"), then restore it.
 */
function withLeft(labels, draw) {
  const saved = LEFT;
  LEFT = Math.max(saved, Math.ceil(Math.max(0, ...labels.map((l) => String(l || '').length)) * 7.2 + 16));
  try {
    return draw();
  } finally {
    LEFT = saved;
  }
}

/** A y-axis title, rotated, at the left edge. */
function yTitle(text, top, y0) {
  const cy = (top + y0) / 2;
  return svg('text', { class: 'axis-title', x: 12, y: cy, transform: `rotate(-90 12 ${cy})`, 'text-anchor': 'middle', fill: '#555' }, text);
}

/**
 * A hover read-out over a plot area: a vertical rule and a text line saying `text(t)`
 * for the data value under the pointer (`invert(px)` → data value).
 */
function hoverLayer(g, area, invert, text) {
  const rule = svg('line', { class: 'hover-rule', x1: 0, x2: 0, y1: area.top, y2: area.bottom, stroke: '#1d2125', 'stroke-dasharray': '2 2', visibility: 'hidden' });
  const label = svg('text', { class: 'hover-readout', x: area.left + 4, y: area.top + 12, visibility: 'hidden' });
  const bg = svg('rect', { x: area.left, y: area.top, width: area.right - area.left, height: area.bottom - area.top, fill: 'transparent' });
  const move = (ev) => {
    const r = g.getBoundingClientRect();
    const vb = g.viewBox.baseVal;
    const px = ((ev.clientX - r.left) / r.width) * vb.width;
    if (px < area.left || px > area.right) return;
    rule.setAttribute('x1', px);
    rule.setAttribute('x2', px);
    rule.setAttribute('visibility', 'visible');
    label.textContent = text(invert(px));
    const right = px > (area.left + area.right) / 2;
    label.setAttribute('x', right ? px - 6 : px + 6);
    label.setAttribute('text-anchor', right ? 'end' : 'start');
    label.setAttribute('visibility', 'visible');
  };
  bg.addEventListener('mousemove', move);
  g.addEventListener('mouseleave', () => {
    rule.setAttribute('visibility', 'hidden');
    label.setAttribute('visibility', 'hidden');
  });
  g.append(bg, rule, label);
}

/** About five "nice" ticks covering [lo, hi]. */
export function niceTicks(lo, hi, count = 5) {
  if (!(hi > lo)) {
    hi = lo + 1;
  }
  const raw = (hi - lo) / count;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw) || 10 * mag;
  // From the last step at or below lo to the first at or above hi, so the ticks cover
  // every value drawn.
  const ticks = [];
  const end = Math.ceil(hi / step - 1e-9) * step;
  for (let v = Math.floor(lo / step + 1e-9) * step; v <= end + step * 1e-9 && ticks.length < 50; v += step) ticks.push(+v.toFixed(10));
  return ticks;
}

function axis(x, y0, ticks, unit, height, top = 10) {
  return svg(
    'g',
    { class: 'axis' },
    ticks.map((t) =>
      svg(
        'g',
        {},
        svg('line', { x1: x(t), x2: x(t), y1: top, y2: y0, stroke: '#e3e6ea' }),
        svg('text', { x: x(t), y: y0 + 16, 'text-anchor': 'middle' }, `${t}`),
      ),
    ),
    unit ? svg('text', { x: LEFT + (W - LEFT - RIGHT) / 2, y: y0 + 32, 'text-anchor': 'middle', fill: '#555' }, unit) : null,
  );
}

/** Deterministic jitter in [-1, 1] for point i (so redraws do not shuffle the strip). */
function jitter(i) {
  const s = Math.sin((i + 1) * 12.9898) * 43758.5453;
  return (s - Math.floor(s)) * 2 - 1;
}

/**
 * Box + strip plot of mission times, one row per team, with the mean and its 95 % CI.
 * @param {{team: string, times: number[], mean?: number, ci95?: [number, number]}[]} rows
 */
export function distributionChart(rows) {
  return withLeft(rows.map((r) => r.label || TEAM_LABEL[r.team] || r.team), () => drawDistribution(rows));
}

function drawDistribution(rows) {
  const rowH = 70;
  const height = rows.length * rowH + 56;
  const all = rows.flatMap((r) => [...r.times, ...(r.ci95 || [])]).filter(Number.isFinite);
  const lo = all.length ? Math.min(...all) : 0;
  const hi = all.length ? Math.max(...all) : 1;
  const pad = (hi - lo) * 0.08 || Math.max(1, hi * 0.1);
  const ticks = niceTicks(Math.max(0, lo - pad), hi + pad);
  const x0 = ticks[0];
  const x1 = ticks[ticks.length - 1];
  const x = (v) => LEFT + ((v - x0) / (x1 - x0 || 1)) * (W - LEFT - RIGHT);
  const y0 = rows.length * rowH + 16;
  const g = svg(
    'svg',
    { class: 'chart', viewBox: `0 0 ${W} ${height}`, role: 'img', 'aria-label': 'Mission time distribution per team, box and strip plot with mean and 95 % confidence interval' },
    axis(x, y0, ticks, 'mission time, s', height),
  );
  rows.forEach((r, k) => {
    const cy = 16 + k * rowH + rowH / 2;
    const color = COLORS[r.team] || '#777';
    g.append(svg('text', { x: LEFT - 8, y: cy + 4, 'text-anchor': 'end', 'font-weight': 600 }, r.label || TEAM_LABEL[r.team] || r.team));
    const s = [...r.times].filter(Number.isFinite).sort((a, b) => a - b);
    if (!s.length) {
      g.append(svg('text', { x: LEFT + 8, y: cy + 4, fill: '#666' }, 'no successful runs'));
      return;
    }
    const q1 = quantile(s, 0.25);
    const q2 = quantile(s, 0.5);
    const q3 = quantile(s, 0.75);
    const iqr = q3 - q1;
    const wlo = s.find((v) => v >= q1 - 1.5 * iqr);
    const whi = [...s].reverse().find((v) => v <= q3 + 1.5 * iqr);
    g.append(
      svg('line', { x1: x(wlo), x2: x(whi), y1: cy, y2: cy, stroke: color, 'stroke-width': 1.5 }),
      svg('rect', { x: x(q1), y: cy - 14, width: Math.max(1, x(q3) - x(q1)), height: 28, fill: color, 'fill-opacity': 0.18, stroke: color, 'stroke-width': 1.5 }),
      svg('line', { x1: x(q2), x2: x(q2), y1: cy - 14, y2: cy + 14, stroke: color, 'stroke-width': 3 }),
    );
    s.forEach((v, i) => {
      g.append(svg('circle', { class: 'pt', 'data-team': r.team, 'data-value': v, cx: x(v), cy: cy + jitter(i) * 10, r: 3, fill: color, 'fill-opacity': 0.75, stroke: '#fff', 'stroke-width': 0.5 }, svg('title', {}, `${v.toFixed(1)} s`)));
    });
    if (Number.isFinite(r.mean)) {
      const my = cy + 22;
      if (r.ci95) {
        g.append(
          svg('line', { x1: x(r.ci95[0]), x2: x(r.ci95[1]), y1: my, y2: my, stroke: '#222', 'stroke-width': 2 }),
          svg('line', { x1: x(r.ci95[0]), x2: x(r.ci95[0]), y1: my - 4, y2: my + 4, stroke: '#222', 'stroke-width': 2 }),
          svg('line', { x1: x(r.ci95[1]), x2: x(r.ci95[1]), y1: my - 4, y2: my + 4, stroke: '#222', 'stroke-width': 2 }),
        );
      }
      const mx = x(r.mean);
      g.append(svg('path', { d: `M${mx} ${my - 5}L${mx + 5} ${my}L${mx} ${my + 5}L${mx - 5} ${my}Z`, fill: '#222' }, svg('title', {}, `mean ${r.mean.toFixed(1)} s`)));
    }
  });
  return g;
}

/**
 * Stacked horizontal bars: mean search time + mean rescue time per team.
 * @param {{team: string, search?: number, rescue?: number}[]} rows
 */
export function stackedBars(rows) {
  return withLeft(rows.map((r) => r.label || TEAM_LABEL[r.team] || r.team), () => drawStackedBars(rows));
}

function drawStackedBars(rows) {
  const rowH = 40;
  const height = rows.length * rowH + 72;
  const totals = rows.map((r) => (r.search || 0) + (r.rescue || 0));
  const ticks = niceTicks(0, Math.max(1, ...totals) * 1.05);
  const x1 = ticks[ticks.length - 1];
  const x = (v) => LEFT + (v / x1) * (W - LEFT - RIGHT);
  const y0 = rows.length * rowH + 14;
  const g = svg(
    'svg',
    { class: 'chart', viewBox: `0 0 ${W} ${height}`, role: 'img', 'aria-label': 'Mean search time and mean rescue time per team, stacked' },
    svg(
      'defs',
      {},
      Object.entries({ uav_ugv: COLORS.uav_ugv, slam_ugv: COLORS.slam_ugv }).map(([team, c]) =>
        svg(
          'pattern',
          { id: `hatch-${team}`, width: 6, height: 6, patternUnits: 'userSpaceOnUse', patternTransform: 'rotate(45)' },
          svg('rect', { width: 6, height: 6, fill: c, 'fill-opacity': 0.25 }),
          svg('line', { x1: 0, y1: 0, x2: 0, y2: 6, stroke: c, 'stroke-width': 3 }),
        ),
      ),
    ),
    axis(x, y0, ticks, 'seconds', height),
  );
  rows.forEach((r, k) => {
    const cy = 14 + k * rowH + rowH / 2;
    const color = COLORS[r.team] || '#777';
    g.append(svg('text', { x: LEFT - 8, y: cy + 4, 'text-anchor': 'end', 'font-weight': 600 }, r.label || TEAM_LABEL[r.team] || r.team));
    const s = Number.isFinite(r.search) ? r.search : 0;
    const q = Number.isFinite(r.rescue) ? r.rescue : 0;
    if (!Number.isFinite(r.search) && !Number.isFinite(r.rescue)) {
      g.append(svg('text', { x: LEFT + 8, y: cy + 4, fill: '#666' }, 'no data'));
      return;
    }
    const label = Number.isFinite(r.rescue)
      ? `${Number.isFinite(r.search) ? s.toFixed(1) : '–'} + ${q.toFixed(1)} s`
      : `search ${s.toFixed(1)} s, no rescue time`;
    // Outside the bar when there is room, else inside it in white.
    const end = x(s + q);
    const inside = end + 8 + label.length * 6.5 > W;
    g.append(
      svg('rect', { x: x(0), y: cy - 12, width: Math.max(0, x(s) - x(0)), height: 24, fill: color }, svg('title', {}, `search ${s.toFixed(1)} s`)),
      svg('rect', { x: x(s), y: cy - 12, width: Math.max(0, x(s + q) - x(s)), height: 24, fill: `url(#hatch-${r.team})`, stroke: color }, svg('title', {}, `rescue ${q.toFixed(1)} s`)),
      svg('text', inside ? { x: end - 6, y: cy + 4, 'text-anchor': 'end', style: 'fill:#fff;font-weight:600' } : { x: end + 6, y: cy + 4 }, label),
    );
  });
  const ly = height - 4;
  g.append(
    svg('rect', { x: LEFT, y: ly - 10, width: 14, height: 12, fill: '#666' }),
    svg('text', { x: LEFT + 20, y: ly }, 'search (solid)'),
    svg('rect', { x: LEFT + 130, y: ly - 10, width: 14, height: 12, fill: '#fff', stroke: '#666' }),
    svg('text', { x: LEFT + 150, y: ly }, 'rescue (hatched)'),
  );
  return g;
}

/**
 * A ratio of two teams' times (the drone team's ÷ the ground team's, or `opts.sides`
 * `[first, second]` by name) with its CI against the line ratio = 1. `opts.bound`: `upper` (the
 * ratio is at most the value: an arrow towards 0 from it, labelled "≤"), `lower` (at least:
 * an arrow away from 0, "≥"), `both` (no ratio: a note), else a point with its interval.
 */
export function ratioChart(ratio, ci95, opts = {}) {
  const height = 84;
  const hi = Math.max(2, ...(ci95 || [ratio]).map((v) => v * 1.15));
  const ticks = niceTicks(0, hi, 5);
  const x1 = ticks[ticks.length - 1];
  const x = (v) => LEFT + (Math.min(v, x1) / x1) * (W - LEFT - RIGHT);
  const cy = 22;
  const bound = opts.bound && opts.bound !== 'value' ? opts.bound : null;
  const [first, second] = opts.sides || ['drone team', 'ground team'];
  const g = svg(
    'svg',
    { class: 'chart ratio-chart', 'data-bound': bound || 'value', viewBox: `0 0 ${W} ${height}`, role: 'img', 'aria-label': `${first} to ${second} ${opts.label || 'ratio'}${bound ? ` (a bound: ${bound})` : ' with 95 % confidence interval'}` },
    axis(x, 38, ticks, `× (${first} time ÷ ${second} time; < 1: ${first} is sooner)`, height),
    svg('text', { x: LEFT - 8, y: cy + 4, 'text-anchor': 'end', 'font-weight': 600 }, opts.label || `${first} ÷ ${second}`),
    svg('line', { x1: x(1), x2: x(1), y1: 6, y2: 38, stroke: '#999', 'stroke-dasharray': '4 3' }),
  );
  if (bound === 'both') {
    g.append(svg('text', { x: LEFT + 8, y: cy + 4, fill: '#b8430a' }, 'no ratio: both teams stopped at the limit'));
    return g;
  }
  if (bound) {
    const to = bound === 'upper' ? x(0) + 2 : x(x1) - 2;
    const dir = bound === 'upper' ? -1 : 1;
    g.append(
      svg('line', { class: 'bound-arrow', x1: x(ratio), x2: to, y1: cy, y2: cy, stroke: COLORS.uav_ugv, 'stroke-width': 2.5, 'stroke-dasharray': '6 3' }),
      svg('path', { d: `M${to},${cy} l${-dir * 8},-5 v10 Z`, fill: COLORS.uav_ugv }),
      svg('line', { x1: x(ratio), x2: x(ratio), y1: cy - 9, y2: cy + 9, stroke: '#222', 'stroke-width': 3 }),
      svg('text', { class: 'bound-label', x: x(ratio) + (bound === 'upper' ? 6 : -6), y: cy - 8, 'text-anchor': bound === 'upper' ? 'start' : 'end', 'font-weight': 600 }, `${bound === 'upper' ? '≤' : '≥'} ${ratio.toFixed(2)} (${bound === 'upper' ? 'at most' : 'at least'}: a bound)`),
    );
    return g;
  }
  if (ci95) g.append(svg('line', { x1: x(ci95[0]), x2: x(ci95[1]), y1: cy, y2: cy, stroke: '#222', 'stroke-width': 2.5 }));
  g.append(svg('circle', { cx: x(ratio), cy, r: 5, fill: COLORS.uav_ugv, stroke: '#222' }, svg('title', {}, `${ratio.toFixed(3)}${ci95 ? ` (95 % CI ${ci95[0].toFixed(3)} – ${ci95[1].toFixed(3)})` : ''}`)));
  return g;
}

/**
 * Rescue curves: for each team, the fraction of victims reached by time t (solid, with
 * its 95 % band as a step-shaped region) and of runs with every victim reached (dashed),
 * as step functions from (0, 0). Points are the service's Kaplan–Meier steps
 * `{t, fraction, ci95}`. The time axis ends a margin after the last step, not at the
 * limit; the limit is marked (a line when in range, else a note at the right edge). A
 * team whose RMST is a bound (`opts.bound`) is labelled so in the legend.
 * @param {{team: string, victims: {t: number, fraction: number, ci95: ?[number, number]}[], runs: object[]}[]} series
 * @param {?number} limit the time limit, s
 * @param {{bound?: {uav: boolean, slam: boolean}}} opts
 */
export function curveChart(series, limit, opts = {}) {
  const height = 250;
  const top = 40;
  const y0 = height - 44;
  const lastT = Math.max(1, ...series.flatMap((s) => [...s.victims, ...s.runs].map((p) => p.t)));
  // The action plus a margin; the limit too when it is close enough not to squash it.
  let tEnd = lastT * 1.12 + 2;
  if (limit && limit <= tEnd * 1.25) tEnd = Math.max(tEnd, limit * 1.03);
  const ticks = niceTicks(0, tEnd, 6);
  const x1 = ticks[ticks.length - 1];
  const x = (t) => LEFT + (Math.min(t, x1) / x1) * (W - LEFT - RIGHT);
  const y = (f) => y0 - f * (y0 - top);
  // A step function from (0, 0); `extend`: on to the axis' end.
  const step = (pts, pick, extend = true) => {
    let d = `M${x(0)},${y(0)}`;
    for (const p of pts) d += ` H${x(p.t)} V${y(pick(p))}`;
    return extend ? `${d} H${x(x1)}` : d;
  };
  const g = svg(
    'svg',
    { class: 'chart curves', viewBox: `0 0 ${W} ${height}`, role: 'img', 'aria-label': 'Rescue curves: fraction of victims and of runs with every victim reached by time t, with 95 % bands' },
    axis(x, y0, ticks, 'time since launch, s', height, top),
    [0, 0.25, 0.5, 0.75, 1].map((f) => [
      svg('line', { x1: LEFT, x2: W - RIGHT, y1: y(f), y2: y(f), stroke: f === 0 ? '#aab2bd' : '#e3e6ea' }),
      svg('text', { x: LEFT - 8, y: y(f) + 4, 'text-anchor': 'end' }, `${Math.round(f * 100)} %`),
    ]),
    yTitle('reached by time t, %', top, y0),
  );
  if (limit) {
    if (limit <= x1) {
      g.append(
        svg('line', { class: 'limit', x1: x(limit), x2: x(limit), y1: top - 4, y2: y0, stroke: '#b8430a', 'stroke-dasharray': '4 3' }),
        svg('text', { x: x(limit) - 4, y: top - 6, 'text-anchor': 'end', fill: '#b8430a' }, `time limit ${limit} s`),
      );
    } else {
      g.append(svg('text', { class: 'limit', x: W - RIGHT, y: top - 6, 'text-anchor': 'end', fill: '#b8430a' }, `time limit ${limit} s →`));
    }
  }
  for (const s of series) {
    const color = COLORS[s.team];
    const banded = s.victims.filter((p) => Array.isArray(p.ci95));
    if (banded.length) {
      // Upper edge forward and lower edge back, both as steps; the band holds its last
      // values to the axis' end as the curve does.
      let d = `M${x(banded[0].t)},${y(banded[0].ci95[1])}`;
      for (let i = 1; i < banded.length; i += 1) d += ` H${x(banded[i].t)} V${y(banded[i].ci95[1])}`;
      d += ` H${x(x1)} V${y(banded[banded.length - 1].ci95[0])}`;
      for (let i = banded.length - 1; i >= 1; i -= 1) d += ` H${x(banded[i].t)} V${y(banded[i - 1].ci95[0])}`;
      d += ` H${x(banded[0].t)} Z`;
      g.append(svg('path', { class: 'band', 'data-team': s.team, d, fill: color, 'fill-opacity': 0.16, stroke: 'none' }));
    }
    const last = (pts) => (pts.length ? pts[pts.length - 1].fraction : 0);
    g.append(svg('path', { class: 'curve', 'data-team': s.team, 'data-kind': 'victims', 'data-last': last(s.victims), 'data-points': s.victims.length, d: step(s.victims, (p) => p.fraction), fill: 'none', stroke: color, 'stroke-width': 2.2 }));
    g.append(svg('path', { class: 'curve', 'data-team': s.team, 'data-kind': 'runs', 'data-last': last(s.runs), 'data-points': s.runs.length, d: step(s.runs, (p) => p.fraction), fill: 'none', stroke: color, 'stroke-width': 1.6, 'stroke-dasharray': '6 3' }));
  }
  const bound = opts.bound || {};
  const name = (s) => `${s.label || TEAM_LABEL[s.team]}${(s.team === 'slam_ugv' && bound.slam) || (s.team === 'uav_ugv' && bound.uav) ? ' (time ≥ limit)' : ''}`;
  g.append(legendRow([
    ...series.map((s) => ({ color: COLORS[s.team], label: name(s) })),
    { color: '#555', dash: '', label: 'victims' },
    { color: '#555', dash: '6 3', label: 'runs, all reached' },
    { color: '#555', opacity: 0.2, label: '95 % band' },
  ], 8, 16));
  const at = (pts, t) => {
    let f = 0;
    for (const p of pts) if (p.t <= t) f = p.fraction;
    return f;
  };
  hoverLayer(g, { left: LEFT, right: W - RIGHT, top, bottom: y0 }, (px) => ((px - LEFT) / (W - LEFT - RIGHT)) * x1, (t) =>
    `t = ${t.toFixed(0)} s: ${series.map((s) => `${s.label || TEAM_LABEL[s.team]} ${Math.round(at(s.victims, t) * 100)} % of victims, ${Math.round(at(s.runs, t) * 100)} % of runs`).join('; ')}`);
  return g;
}

/**
 * A statistic against one sweep axis: for each series a line through its points with its
 * 95 % band shaded. `xs` are the axis values (numbers are placed on a scale, anything else
 * at even steps in the given order); each series' `points` holds, per x, `{value, ci95}`
 * (null values leave a gap).
 * @param {{key: string, label: string, color: string, points: ({value: ?number, ci95: ?[number, number]})[]}[]} series
 * @param {any[]} xs
 * @param {{xLabel: string, yLabel: string, yMin?: number, yMax?: number, reference?: number}} opts
 */
export function lineBandChart(series, xs, opts) {
  const height = 270;
  const top = 34;
  const y0 = height - 44;
  // Categories (`opts.categorical`, e.g. layout seeds, or values that are not numbers):
  // evenly spaced, each series a dot with its interval, nothing joined — there is no
  // trend between unrelated layouts to draw.
  const categorical = !!opts.categorical || !xs.every((v) => Number.isFinite(v));
  const xv = categorical ? xs.map((_, i) => i) : xs;
  const xlo = Math.min(...xv);
  const xhi = Math.max(...xv);
  const span = xhi - xlo || 1;
  const x = (v) => LEFT + 14 + ((v - xlo) / span) * (W - LEFT - RIGHT - 28);
  const vals = series.flatMap((s) => s.points.flatMap((p) => [p.value, ...(p.ci95 || [])])).filter(Number.isFinite);
  if (opts.reference !== undefined) vals.push(opts.reference);
  const lo = opts.yMin ?? Math.min(0, ...vals);
  const hi = opts.yMax ?? Math.max(lo + 1, ...vals) * 1.05;
  const ticks = niceTicks(lo, hi, 4);
  const t0 = ticks[0];
  const t1 = ticks[ticks.length - 1];
  const y = (v) => y0 - ((v - t0) / (t1 - t0 || 1)) * (y0 - top);
  const g = svg(
    'svg',
    { class: 'chart sweep-line', viewBox: `0 0 ${W} ${height}`, role: 'img', 'aria-label': `${opts.yLabel} against ${opts.xLabel}, ${categorical ? 'a dot per category and team with its 95 % interval' : 'one line per team with its 95 % band'}`, 'data-categorical': categorical ? 'true' : 'false' },
    ticks.map((t) => [
      svg('line', { x1: LEFT, x2: W - RIGHT, y1: y(t), y2: y(t), stroke: '#e3e6ea' }),
      svg('text', { x: LEFT - 8, y: y(t) + 4, 'text-anchor': 'end' }, `${t}`),
    ]),
    xs.map((v, i) => svg('text', { x: x(xv[i]), y: y0 + 16, 'text-anchor': 'middle' }, String(v))),
    svg('text', { class: 'axis-title', x: LEFT + (W - LEFT - RIGHT) / 2, y: y0 + 34, 'text-anchor': 'middle', fill: '#555' }, opts.xLabel),
    yTitle(opts.yTitle || opts.yLabel, top, y0),
  );
  if (opts.reference !== undefined) {
    g.append(svg('line', { x1: LEFT, x2: W - RIGHT, y1: y(opts.reference), y2: y(opts.reference), stroke: '#999', 'stroke-dasharray': '4 3' }));
  }
  series.forEach((s, k) => {
    const shift = categorical && series.length > 1 ? (k - (series.length - 1) / 2) * 7 : 0;
    const pts = s.points.map((p, i) => ({ ...p, x: x(xv[i]) + shift }));
    const values = s.points.map((p) => (Number.isFinite(p.value) ? p.value : null));
    if (categorical) {
      const marks = svg('g', { class: 'dots', 'data-team': s.key, 'data-values': JSON.stringify(values) });
      for (const p of pts) {
        if (Array.isArray(p.ci95) && p.ci95.every(Number.isFinite)) marks.append(svg('line', { class: 'whisker', x1: p.x, x2: p.x, y1: y(p.ci95[0]), y2: y(p.ci95[1]), stroke: s.color, 'stroke-width': 2, 'stroke-opacity': 0.5 }));
        if (Number.isFinite(p.value)) marks.append(svg('circle', { cx: p.x, cy: y(p.value), r: 4, fill: s.color }, svg('title', {}, `${s.label}: ${p.value.toFixed(3)}`)));
      }
      g.append(marks);
      return;
    }
    const banded = pts.filter((p) => Array.isArray(p.ci95) && p.ci95.every(Number.isFinite));
    if (banded.length) {
      const upper = banded.map((p) => `${p.x},${y(p.ci95[1])}`).join(' L');
      const lower = [...banded].reverse().map((p) => `${p.x},${y(p.ci95[0])}`).join(' L');
      const d = banded.length === 1 ? `M${banded[0].x - 4},${y(banded[0].ci95[1])} H${banded[0].x + 4} V${y(banded[0].ci95[0])} H${banded[0].x - 4} Z` : `M${upper} L${lower} Z`;
      g.append(svg('path', { class: 'band', 'data-team': s.key, d, fill: s.color, 'fill-opacity': 0.15, stroke: 'none' }));
    }
    let d = '';
    let pen = false;
    for (const p of pts) {
      if (!Number.isFinite(p.value)) {
        pen = false;
        continue;
      }
      d += `${pen ? ' L' : ' M'}${p.x},${y(p.value)}`;
      pen = true;
    }
    g.append(svg('path', { class: 'line', 'data-team': s.key, 'data-values': JSON.stringify(values), d: d.trim() || 'M0,0', fill: 'none', stroke: s.color, 'stroke-width': 2 }));
    for (const p of pts) {
      if (Number.isFinite(p.value)) g.append(svg('circle', { cx: p.x, cy: y(p.value), r: 3.5, fill: s.color }, svg('title', {}, `${s.label}: ${p.value.toFixed(3)}`)));
    }
  });
  g.append(legendRow([
    ...series.map((q) => ({ color: q.color, dash: '', label: q.label })),
    ...(series.some((q) => q.points.some((p) => Array.isArray(p.ci95))) ? [{ color: '#555', opacity: 0.2, label: categorical ? '95 % interval' : '95 % band' }] : []),
  ], LEFT, 18));
  // Hover: the values at the nearest x.
  hoverLayer(g, { left: LEFT, right: W - RIGHT, top, bottom: y0 }, (px) => {
    let best = 0;
    xv.forEach((v, i) => { if (Math.abs(x(v) - px) < Math.abs(x(xv[best]) - px)) best = i; });
    return best;
  }, (i) => `${opts.xLabel} = ${xs[i]}: ${series.map((q) => {
    const p = q.points[i];
    const ci = p && Array.isArray(p.ci95) && p.ci95.every(Number.isFinite) ? ` [${p.ci95[0].toFixed(2)}, ${p.ci95[1].toFixed(2)}]` : '';
    return `${q.label} ${p && Number.isFinite(p.value) ? p.value.toFixed(3) : '–'}${ci}`;
  }).join('; ')}`);
  return g;
}

/**
 * A heat map of a statistic over two sweep axes: a cell per (x, y) value pair, coloured
 * on a diverging scale around `center` (e.g. 1 for a ratio) or a sequential one, with the
 * value written in the cell; null cells are hatched grey.
 * @param {any[]} xs @param {any[]} ys
 * @param {(i: number, j: number) => ?number} value value of column i, row j
 * @param {{xLabel: string, yLabel: string, label: string, center?: number, digits?: number, mark?: (i: number, j: number) => string}} opts
 *   mark: a prefix for a cell's value, e.g. "≤ " where the value is a bound
 */
export function heatMap(xs, ys, value, opts) {
  const cellH = 34;
  const top = 22;
  const height = top + ys.length * cellH + 44;
  const cellW = (W - LEFT - RIGHT) / xs.length;
  const all = [];
  ys.forEach((_, j) => xs.forEach((__, i) => { const v = value(i, j); if (Number.isFinite(v)) all.push(v); }));
  const lo = Math.min(...all);
  const hi = Math.max(...all);
  const color = (v) => {
    if (!Number.isFinite(v)) return '#eee';
    if (opts.center !== undefined) {
      const r = Math.max(Math.abs(hi - opts.center), Math.abs(opts.center - lo)) || 1;
      const t = Math.max(-1, Math.min(1, (v - opts.center) / r));
      // blue (< center: the drone team better) to white to orange (> center)
      const mix = (a, b, f) => Math.round(a + (b - a) * f);
      return t < 0 ? `rgb(${mix(255, 0, -t)},${mix(255, 114, -t)},${mix(255, 178, -t)})` : `rgb(${mix(255, 230, t)},${mix(255, 159, t)},${mix(255, 0, t)})`;
    }
    const f = hi > lo ? (v - lo) / (hi - lo) : 0.5;
    return `rgb(${Math.round(255 - 255 * f)},${Math.round(255 - 141 * f)},${Math.round(255 - 77 * f)})`;
  };
  // Light text on dark cells (relative luminance of the fill).
  const dark = (rgb) => {
    const m = /rgb\((\d+),(\d+),(\d+)\)/.exec(rgb);
    return m ? 0.2126 * m[1] + 0.7152 * m[2] + 0.0722 * m[3] < 128 : false;
  };
  const g = svg(
    'svg',
    { class: 'chart heatmap', viewBox: `0 0 ${W} ${height}`, role: 'img', 'aria-label': `${opts.label} over ${opts.xLabel} and ${opts.yLabel}` },
    svg('text', { x: LEFT, y: 14, fill: '#555' }, opts.label),
  );
  ys.forEach((yv, j) => {
    const cy = top + j * cellH;
    g.append(svg('text', { x: LEFT - 8, y: cy + cellH / 2 + 4, 'text-anchor': 'end' }, String(yv)));
    xs.forEach((xv, i) => {
      const v = value(i, j);
      const cx = LEFT + i * cellW;
      g.append(
        svg('rect', { class: 'cell', 'data-x': JSON.stringify(xv), 'data-y': JSON.stringify(yv), 'data-value': Number.isFinite(v) ? v : '', x: cx + 1, y: cy + 1, width: cellW - 2, height: cellH - 2, fill: color(v) }, svg('title', {}, `${opts.xLabel} ${xv}, ${opts.yLabel} ${yv}: ${Number.isFinite(v) ? v.toFixed(opts.digits ?? 3) : 'no value'}`)),
        svg('text', { x: cx + cellW / 2, y: cy + cellH / 2 + 4, 'text-anchor': 'middle', 'font-size': 11, fill: dark(color(v)) ? '#fff' : '#111' }, Number.isFinite(v) ? `${opts.mark ? opts.mark(i, j) : ''}${v.toFixed(opts.digits ?? 2)}` : '–'),
      );
    });
  });
  const yb = top + ys.length * cellH;
  xs.forEach((xv, i) => g.append(svg('text', { x: LEFT + i * cellW + cellW / 2, y: yb + 16, 'text-anchor': 'middle' }, String(xv))));
  g.append(svg('text', { x: LEFT + (W - LEFT - RIGHT) / 2, y: yb + 34, 'text-anchor': 'middle', fill: '#555' }, opts.xLabel));
  g.append(svg('text', { x: 12, y: top + 12, fill: '#555', transform: `rotate(-90 12 ${top + 12})`, 'text-anchor': 'end' }, opts.yLabel));
  return g;
}

/**
 * The crossover chart of a sweep: a paired RMST ratio (first ÷ second) against a numeric
 * axis on a log scale, with its 95 % band, the line at 1 and, where the ratio crosses 1
 * once, the crossing and its interval marked (`data-crossover`, `data-ci95`).
 * @param {{x: number, ratio: ?number, ratio_ci95: ?number[]}[]} points ascending x
 * @param {{value: ?number, ci95: ?number[], crossings: number[]}} crossing
 * @param {{xLabel: string, label: string, color: string}} opts
 */
export function crossoverChart(points, crossing, opts) {
  const height = 270;
  const top = 34;
  const y0 = height - 44;
  const xs = points.map((p) => p.x);
  const xlo = Math.min(...xs);
  const xhi = Math.max(...xs);
  const span = xhi - xlo || 1;
  const x = (v) => LEFT + 14 + ((v - xlo) / span) * (W - LEFT - RIGHT - 28);
  const vals = points.flatMap((p) => [p.ratio, ...(p.ratio_ci95 || [])]).filter((v) => Number.isFinite(v) && v > 0);
  vals.push(1);
  // Log scale: ticks at 1, 2, 5 × powers of ten within the range (at least 0.5–2).
  const lo = Math.min(0.5, ...vals) / 1.1;
  const hi = Math.max(2, ...vals) * 1.1;
  const ticks = [];
  for (let e = Math.floor(Math.log10(lo)); e <= Math.ceil(Math.log10(hi)); e++) {
    for (const m of [1, 2, 5]) {
      const t = m * 10 ** e;
      if (t >= lo && t <= hi) ticks.push(+t.toPrecision(3));
    }
  }
  const y = (v) => y0 - ((Math.log(v) - Math.log(lo)) / (Math.log(hi) - Math.log(lo))) * (y0 - top);
  const g = svg(
    'svg',
    { class: 'chart crossover', viewBox: `0 0 ${W} ${height}`, role: 'img', 'aria-label': `${opts.label} against ${opts.xLabel} on a log scale, with its 95 % band and the line at 1`, 'data-crossover': Number.isFinite(crossing.value) ? String(crossing.value) : '' },
    ticks.map((t) => [
      svg('line', { x1: LEFT, x2: W - RIGHT, y1: y(t), y2: y(t), stroke: '#e3e6ea' }),
      svg('text', { x: LEFT - 8, y: y(t) + 4, 'text-anchor': 'end' }, `${t}`),
    ]),
    xs.map((v) => svg('text', { x: x(v), y: y0 + 16, 'text-anchor': 'middle' }, String(v))),
    svg('text', { class: 'axis-title', x: LEFT + (W - LEFT - RIGHT) / 2, y: y0 + 34, 'text-anchor': 'middle', fill: '#555' }, opts.xLabel),
    yTitle('RMST ratio (log scale)', top, y0),
  );
  if (Array.isArray(crossing.ci95) && crossing.ci95.every(Number.isFinite)) {
    const [a, b] = crossing.ci95.map((v) => Math.max(xlo, Math.min(xhi, v)));
    g.append(svg('rect', { class: 'crossover-ci', 'data-ci95': JSON.stringify(crossing.ci95), x: x(a), y: top, width: Math.max(1, x(b) - x(a)), height: y0 - top, fill: '#e69f00', 'fill-opacity': 0.18 }));
  }
  g.append(svg('line', { class: 'one', x1: LEFT, x2: W - RIGHT, y1: y(1), y2: y(1), stroke: '#555', 'stroke-dasharray': '4 3' }));
  const banded = points.filter((p) => Array.isArray(p.ratio_ci95) && p.ratio_ci95.every((v) => Number.isFinite(v) && v > 0));
  if (banded.length > 1) {
    const upper = banded.map((p) => `${x(p.x)},${y(p.ratio_ci95[1])}`).join(' L');
    const lower = [...banded].reverse().map((p) => `${x(p.x)},${y(p.ratio_ci95[0])}`).join(' L');
    g.append(svg('path', { class: 'band', d: `M${upper} L${lower} Z`, fill: opts.color, 'fill-opacity': 0.15, stroke: 'none' }));
  }
  let d = '';
  let pen = false;
  for (const p of points) {
    if (!(Number.isFinite(p.ratio) && p.ratio > 0)) { pen = false; continue; }
    d += `${pen ? ' L' : ' M'}${x(p.x)},${y(p.ratio)}`;
    pen = true;
  }
  g.append(svg('path', { class: 'line', 'data-values': JSON.stringify(points.map((p) => p.ratio)), d: d.trim() || 'M0,0', fill: 'none', stroke: opts.color, 'stroke-width': 2 }));
  for (const p of points) {
    if (Number.isFinite(p.ratio) && p.ratio > 0) g.append(svg('circle', { cx: x(p.x), cy: y(p.ratio), r: 3.5, fill: opts.color }, svg('title', {}, `${opts.xLabel} = ${p.x}: ${p.ratio.toFixed(3)}`)));
  }
  for (const c of crossing.crossings || []) {
    g.append(svg('line', { class: 'crossing', 'data-x': String(c), x1: x(c), x2: x(c), y1: top, y2: y0, stroke: '#d55e00', 'stroke-width': 2 }),
      svg('text', { x: x(c) + 4, y: top + 12, fill: '#d55e00' }, `${+c.toPrecision(3)}`));
  }
  g.append(legendRow([
    { color: opts.color, dash: '', label: opts.label },
    { color: '#555', opacity: 0.2, label: '95 % band' },
    ...(crossing.crossings && crossing.crossings.length ? [{ color: '#d55e00', dash: '', label: 'crosses 1' }] : []),
    ...(Array.isArray(crossing.ci95) ? [{ color: '#e69f00', opacity: 0.35, label: 'its 95 % interval' }] : []),
  ], LEFT, 18));
  return g;
}

/**
 * The deadline chart of a site report: per composition the fraction of runs with everyone
 * reached by time t (the service's Kaplan–Meier steps `{t, fraction, ci95}`, a step
 * function from (0, 0)), and a vertical line at the deadline. Each path carries
 * `data-team` and `data-last`; the deadline line `data-deadline`.
 * @param {{team: string, label: string, color: string, curve: {t: number, fraction: number}[]}[]} series
 * @param {number} deadline s
 * @param {number} limit the time limit, s (the axis' end)
 */
export function deadlineChart(series, deadline, limit) {
  const height = 260;
  const top = 40;
  const y0 = height - 44;
  const tEnd = Math.max(1, deadline, limit || 0) * 1.03;
  const ticks = niceTicks(0, tEnd, 6);
  const x1 = ticks[ticks.length - 1];
  const x = (t) => LEFT + (Math.min(t, x1) / x1) * (W - LEFT - RIGHT);
  const y = (f) => y0 - f * (y0 - top);
  const g = svg(
    'svg',
    { class: 'chart curves deadline', viewBox: `0 0 ${W} ${height}`, role: 'img', 'aria-label': `Fraction of runs with everyone reached by time t, per composition, with the deadline at ${deadline} s` },
    axis(x, y0, ticks, 'time since launch, s', height, top),
    [0, 0.25, 0.5, 0.75, 1].map((f) => [
      svg('line', { x1: LEFT, x2: W - RIGHT, y1: y(f), y2: y(f), stroke: f === 0 ? '#aab2bd' : '#e3e6ea' }),
      svg('text', { x: LEFT - 8, y: y(f) + 4, 'text-anchor': 'end' }, `${Math.round(f * 100)} %`),
    ]),
    yTitle('everyone reached by t, %', top, y0),
    svg('line', { class: 'deadline', 'data-deadline': deadline, x1: x(deadline), x2: x(deadline), y1: top - 4, y2: y0, stroke: '#b8430a', 'stroke-width': 1.5, 'stroke-dasharray': '5 3' }),
    svg('text', { x: x(deadline) - 4, y: top - 6, 'text-anchor': 'end', fill: '#b8430a' }, `deadline ${deadline} s`),
  );
  for (const s of series) {
    let d = `M${x(0)},${y(0)}`;
    for (const p of s.curve) d += ` H${x(p.t)} V${y(p.fraction)}`;
    d += ` H${x(x1)}`;
    const last = s.curve.length ? s.curve[s.curve.length - 1].fraction : 0;
    g.append(svg('path', { class: 'curve', 'data-team': s.team, 'data-last': last, d, fill: 'none', stroke: s.color, 'stroke-width': 2 }));
  }
  g.append(legendRow(series.map((s) => ({ color: s.color, dash: '', label: s.label })), 8, 16));
  const at = (pts, t) => {
    let f = 0;
    for (const p of pts) if (p.t <= t) f = p.fraction;
    return f;
  };
  hoverLayer(g, { left: LEFT, right: W - RIGHT, top, bottom: y0 }, (px) => ((px - LEFT) / (W - LEFT - RIGHT)) * x1, (t) =>
    `t = ${t.toFixed(0)} s: ${series.map((s) => `${s.label} ${Math.round(at(s.curve, t) * 100)} %`).join('; ')}`);
  return g;
}
