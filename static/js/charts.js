// Hand-drawn SVG charts for the Compare page (no chart library: the page must work offline
// and stay small). Every chart takes plain numbers and returns an <svg> element whose
// viewBox scales to its container.

import { svg, quantile, COLORS, TEAM_LABEL } from './util.js';

// Width of the charts in user units = CSS pixels: set by the page from its layout so that
// text stays 12 px at every screen width.
let W = 640;
let LEFT = 96;
const RIGHT = 20;

/** Draw the next charts `width` CSS pixels wide (clamped to 300–760). */
export function setChartWidth(width) {
  W = Math.max(300, Math.min(760, Math.floor(width)));
  LEFT = W < 420 ? 78 : 96;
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

function axis(x, y0, ticks, unit, height) {
  return svg(
    'g',
    { class: 'axis' },
    ticks.map((t) =>
      svg(
        'g',
        {},
        svg('line', { x1: x(t), x2: x(t), y1: 10, y2: y0, stroke: '#e3e6ea' }),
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

/** The UAV/SLAM ratio of mean mission times with its CI, against the line ratio = 1. */
export function ratioChart(ratio, ci95) {
  const height = 60;
  const hi = Math.max(2, ...(ci95 || [ratio]).map((v) => v * 1.1));
  const ticks = niceTicks(0, hi, 4);
  const x1 = ticks[ticks.length - 1];
  const x = (v) => LEFT + (v / x1) * (W - LEFT - RIGHT);
  const cy = 22;
  const g = svg(
    'svg',
    { class: 'chart', viewBox: `0 0 ${W} ${height}`, role: 'img', 'aria-label': 'UAV to SLAM ratio of mean mission times with 95 % confidence interval' },
    axis(x, 38, ticks, '', height),
    svg('text', { x: LEFT - 8, y: cy + 4, 'text-anchor': 'end', 'font-weight': 600 }, 'UAV / SLAM'),
    svg('line', { x1: x(1), x2: x(1), y1: 6, y2: 38, stroke: '#999', 'stroke-dasharray': '4 3' }),
  );
  if (ci95) g.append(svg('line', { x1: x(ci95[0]), x2: x(ci95[1]), y1: cy, y2: cy, stroke: '#222', 'stroke-width': 2.5 }));
  g.append(svg('circle', { cx: x(ratio), cy, r: 5, fill: COLORS.uav_ugv, stroke: '#222' }));
  return g;
}

/**
 * Rescue curves: for each team, the fraction of victims reached by time t (solid, with
 * its 95 % band shaded) and of runs with every victim reached (dashed), as step lines
 * from (0, 0). Points are the service's Kaplan–Meier steps `{t, fraction, ci95}`.
 * @param {{team: string, victims: {t: number, fraction: number, ci95: ?[number, number]}[], runs: object[]}[]} series
 * @param {?number} limit the time limit, s (the x axis ends there)
 */
export function curveChart(series, limit) {
  const height = 190;
  const top = 10;
  const y0 = height - 42;
  const tMax = Math.max(limit || 0, ...series.flatMap((s) => [...s.victims, ...s.runs].map((p) => p.t)), 1);
  const ticks = niceTicks(0, tMax, 5);
  const x1 = ticks[ticks.length - 1];
  const x = (t) => LEFT + (t / x1) * (W - LEFT - RIGHT);
  const y = (f) => y0 - f * (y0 - top);
  // A step line from (0, 0); `extend`: on to the axis' end (a band stops at its last point).
  const step = (pts, pick, extend = true) => {
    let d = `M${x(0)},${y(0)}`;
    for (const p of pts) d += ` H${x(p.t)} V${y(pick(p))}`;
    return extend ? `${d} H${x(x1)}` : d;
  };
  const g = svg(
    'svg',
    { class: 'chart', viewBox: `0 0 ${W} ${height}`, role: 'img', 'aria-label': 'Rescue curves: fraction of victims and of runs with every victim reached by time t, with 95 % bands' },
    axis(x, y0, ticks, 'time s', height),
    [0, 0.5, 1].map((f) => [
      svg('line', { x1: LEFT, x2: W - RIGHT, y1: y(f), y2: y(f), stroke: '#e3e6ea' }),
      svg('text', { x: LEFT - 8, y: y(f) + 4, 'text-anchor': 'end' }, `${Math.round(f * 100)} %`),
    ]),
  );
  for (const s of series) {
    const color = COLORS[s.team];
    const banded = s.victims.filter((p) => Array.isArray(p.ci95));
    if (banded.length) {
      const upper = step(banded, (p) => p.ci95[1], false);
      const lower = banded.map((p) => `${x(p.t)},${y(p.ci95[0])}`).reverse().join(' L');
      g.append(svg('path', { class: 'band', 'data-team': s.team, d: `${upper} V${y(banded[banded.length - 1].ci95[0])} L${lower} Z`, fill: color, 'fill-opacity': 0.12, stroke: 'none' }));
    }
    const last = (pts) => (pts.length ? pts[pts.length - 1].fraction : 0);
    g.append(svg('path', { class: 'curve', 'data-team': s.team, 'data-kind': 'victims', 'data-last': last(s.victims), 'data-points': s.victims.length, d: step(s.victims, (p) => p.fraction), fill: 'none', stroke: color, 'stroke-width': 2 }));
    g.append(svg('path', { class: 'curve', 'data-team': s.team, 'data-kind': 'runs', 'data-last': last(s.runs), 'data-points': s.runs.length, d: step(s.runs, (p) => p.fraction), fill: 'none', stroke: color, 'stroke-width': 1.5, 'stroke-dasharray': '5 3' }));
  }
  series.forEach((s, i) => {
    g.append(svg('text', { x: LEFT + 8 + i * 170, y: top + 12, fill: COLORS[s.team], 'font-weight': 600 }, s.label || TEAM_LABEL[s.team]));
  });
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
  const height = 250;
  const top = 34;
  const y0 = height - 44;
  const numeric = xs.every((v) => Number.isFinite(v));
  const xv = numeric ? xs : xs.map((_, i) => i);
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
    { class: 'chart sweep-line', viewBox: `0 0 ${W} ${height}`, role: 'img', 'aria-label': `${opts.yLabel} against ${opts.xLabel}, one line per team with its 95 % band` },
    ticks.map((t) => [
      svg('line', { x1: LEFT, x2: W - RIGHT, y1: y(t), y2: y(t), stroke: '#e3e6ea' }),
      svg('text', { x: LEFT - 8, y: y(t) + 4, 'text-anchor': 'end' }, `${t}`),
    ]),
    xs.map((v, i) => svg('text', { x: x(xv[i]), y: y0 + 16, 'text-anchor': 'middle' }, String(v))),
    svg('text', { x: LEFT + (W - LEFT - RIGHT) / 2, y: y0 + 34, 'text-anchor': 'middle', fill: '#555' }, opts.xLabel),
    svg('text', { x: 12, y: 12, fill: '#555' }, opts.yLabel),
  );
  if (opts.reference !== undefined) {
    g.append(svg('line', { x1: LEFT, x2: W - RIGHT, y1: y(opts.reference), y2: y(opts.reference), stroke: '#999', 'stroke-dasharray': '4 3' }));
  }
  series.forEach((s, k) => {
    const pts = s.points.map((p, i) => ({ ...p, x: x(xv[i]) }));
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
    const values = s.points.map((p) => (Number.isFinite(p.value) ? p.value : null));
    g.append(svg('path', { class: 'line', 'data-team': s.key, 'data-values': JSON.stringify(values), d: d.trim() || 'M0,0', fill: 'none', stroke: s.color, 'stroke-width': 2 }));
    for (const p of pts) {
      if (Number.isFinite(p.value)) g.append(svg('circle', { cx: p.x, cy: y(p.value), r: 3.5, fill: s.color }, svg('title', {}, `${s.label}: ${p.value.toFixed(3)}`)));
    }
    g.append(svg('text', { x: LEFT + 8 + k * 170, y: 28, fill: s.color, 'font-weight': 600 }, s.label));
  });
  return g;
}

/**
 * A heat map of a statistic over two sweep axes: a cell per (x, y) value pair, coloured
 * on a diverging scale around `center` (e.g. 1 for a ratio) or a sequential one, with the
 * value written in the cell; null cells are hatched grey.
 * @param {any[]} xs @param {any[]} ys
 * @param {(i: number, j: number) => ?number} value value of column i, row j
 * @param {{xLabel: string, yLabel: string, label: string, center?: number, digits?: number}} opts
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
        svg('text', { x: cx + cellW / 2, y: cy + cellH / 2 + 4, 'text-anchor': 'middle', 'font-size': 11, fill: dark(color(v)) ? '#fff' : '#111' }, Number.isFinite(v) ? v.toFixed(opts.digits ?? 2) : '–'),
      );
    });
  });
  const yb = top + ys.length * cellH;
  xs.forEach((xv, i) => g.append(svg('text', { x: LEFT + i * cellW + cellW / 2, y: yb + 16, 'text-anchor': 'middle' }, String(xv))));
  g.append(svg('text', { x: LEFT + (W - LEFT - RIGHT) / 2, y: yb + 34, 'text-anchor': 'middle', fill: '#555' }, opts.xLabel));
  g.append(svg('text', { x: 12, y: top + 12, fill: '#555', transform: `rotate(-90 12 ${top + 12})`, 'text-anchor': 'end' }, opts.yLabel));
  return g;
}
