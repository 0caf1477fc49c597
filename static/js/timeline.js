// The timeline under the arena (Live and Replay): one lane per kind of event — detections,
// reports sent by radio, arrivals at victims, detours (a target given up or an obstacle
// avoided) and collisions — as markers placed at their simulated time, a cursor at the
// time shown, the time limit marked, and below it small time-series plots of the mission:
// the UGV's distance to its next goal (m), its speed (m/s) and the victims detected and
// reached so far. A click on a marker or a plot asks the page to seek there (`onSeek(t)`);
// hovering a plot reads its value out at that time.
//
// For tests and tools: every marker is `[data-marker=KIND][data-t=SECONDS]` inside
// `#timeline`; the cursor is `#timeline-cursor[data-t]`.

import { el, svg, COLORS } from './util.js';
import { niceTicks } from './charts.js';

/** The lanes, in order: kind → [label, colour]. */
export const LANES = {
  detection: ['detections', COLORS.victim],
  report: ['reports', COLORS.uav],
  arrival: ['arrivals', COLORS.tagged],
  detour: ['detours', COLORS.detour],
  collision: ['collisions', '#555'],
  battery: ['battery swaps', '#2A88C8'],
};

/** The lane of a recorded event (`kind` of the live stream / `…/events`), or null. */
export function laneOf(e) {
  switch (e.kind) {
    case 'victim_detected':
      return 'detection';
    case 'message_sent':
      return 'report';
    case 'victim_reached':
      return 'arrival';
    case 'target_abandoned':
      return 'detour';
    case 'phase_changed':
      return e.phase === 'avoid_obstacle' ? 'detour' : null;
    case 'collision':
      return 'collision';
    case 'landed_for_swap':
      return 'battery';
    default:
      return null;
  }
}

const LEFT = 96;
const RIGHT = 14;
const LANE_H = 16;
const PLOT_H = 58;

/** One sample of the plotted series from a frame: {t, dist, speed, detected, reached}. */
function sample(f, prev, detectedAt) {
  const g = f.ugv;
  const goal = g && (g.detour || g.target);
  const dist = goal ? Math.hypot(goal[0] - g.position[0], goal[1] - g.position[1]) : null;
  let speed = null;
  if (g && prev && prev.ugv && f.t > prev.t) speed = Math.hypot(g.position[0] - prev.ugv.position[0], g.position[1] - prev.ugv.position[1]) / (f.t - prev.t);
  const vs = f.victims || [];
  const detected = vs.filter((v) => v.tagged || (detectedAt.has(v.id) && detectedAt.get(v.id) <= f.t + 1e-9)).length;
  const reached = vs.filter((v) => v.reached).length;
  return { t: f.t, dist, speed, detected, reached, total: vs.length };
}

/** The timeline widget of one mission. */
export class Timeline {
  /** @param {{onSeek?: (t: number) => void, seekable?: boolean}} opts */
  constructor(opts = {}) {
    this.onSeek = opts.onSeek || null;
    this.events = [];
    this.samples = [];
    this.detectedAt = new Map();
    this.cursor = 0;
    this.limit = null;
    this.end = 0;
    this.width = 700;
    this.hover = null;
    this.strip = el('div', { class: 'timeline-strip' });
    this.plots = el('div', { class: 'timeline-plots' });
    this.readout = el('div', { class: 'small muted timeline-readout', 'aria-live': 'off' }, opts.seekable === false ? 'Markers: hover for what happened.' : 'Click a marker or a plot to jump there; hover a plot to read its value.');
    this.node = el('section', { class: 'timeline', id: 'timeline', 'aria-label': 'Timeline of the mission' }, this.strip, this.plots, this.readout);
    this.pending = 0;
    this.resizeObserver = new ResizeObserver(() => {
      const w = Math.floor(this.node.clientWidth);
      if (w > 0 && Math.abs(w - this.width) > 4) {
        this.width = w;
        this.render();
      }
    });
    this.resizeObserver.observe(this.node);
  }

  destroy() {
    this.resizeObserver.disconnect();
    clearTimeout(this.pending);
  }

  /** Every recorded event at once ({t, kind, …} as the API gives them). */
  setEvents(events) {
    this.events = events.map((e) => ({ ...e, lane: laneOf(e) })).filter((e) => e.lane);
    for (const e of events) if (e.kind === 'victim_detected' && e.victim_id && !this.detectedAt.has(e.victim_id)) this.detectedAt.set(e.victim_id, e.t);
    this.schedule();
  }

  /** One more event (live). */
  addEvent(e) {
    if (e.kind === 'victim_detected' && e.victim_id && !this.detectedAt.has(e.victim_id)) this.detectedAt.set(e.victim_id, e.t);
    const lane = laneOf(e);
    if (lane) {
      this.events.push({ ...e, lane });
      this.schedule();
    }
  }

  /** Every frame at once (replay). */
  setFrames(frames) {
    this.samples = frames.map((f, i) => sample(f, frames[i - 1], this.detectedAt));
    this.end = frames.length ? frames[frames.length - 1].t : 0;
    this.schedule();
  }

  /** One more frame (live); plotted at most every few frames' worth of time. */
  addFrame(f) {
    const prev = this.lastFrame;
    this.lastFrame = f;
    const last = this.samples[this.samples.length - 1];
    if (last && f.t - last.t < 0.45) return;
    this.samples.push(sample(f, prev, this.detectedAt));
    this.end = Math.max(this.end, f.t);
    this.schedule(400);
  }

  /** The mission's time limit, s (marked on the axis; the axis ends after the last event). */
  setLimit(limit) {
    this.limit = Number.isFinite(limit) && limit > 0 ? limit : null;
    this.schedule();
  }

  /** The time shown by the page (a cursor line). */
  setCursor(t) {
    this.cursor = t;
    if (this.cursorLines) {
      const x = this.x(t);
      for (const l of this.cursorLines) {
        l.setAttribute('x1', x);
        l.setAttribute('x2', x);
      }
      const c = this.node.querySelector('#timeline-cursor');
      if (c) c.dataset.t = t.toFixed(3);
    }
  }

  /** Redraw soon (at most once per `delayMs`: live frames arrive at up to 100 Hz of sim time). */
  schedule(delayMs = 60) {
    if (this.pending) return;
    this.pending = setTimeout(() => {
      this.pending = 0;
      this.render();
    }, delayMs);
  }

  /** The time axis' end: the last thing that happened plus a margin, never past the limit's margin. */
  axisEnd() {
    const lastEvent = this.events.length ? this.events[this.events.length - 1].t : 0;
    const last = Math.max(this.end, lastEvent, 1);
    return last * 1.05 + 1;
  }

  x(t) {
    return LEFT + (Math.max(0, t) / this.tMax) * (this.width - LEFT - RIGHT);
  }

  tAt(clientX, svgNode) {
    const r = svgNode.getBoundingClientRect();
    const px = ((clientX - r.left) / r.width) * this.width;
    return Math.max(0, Math.min(this.tMax, ((px - LEFT) / (this.width - LEFT - RIGHT)) * this.tMax));
  }

  render() {
    this.width = Math.max(320, Math.floor(this.node.clientWidth) || this.width);
    const ticks = niceTicks(0, this.axisEnd(), 6);
    this.tMax = ticks[ticks.length - 1];
    const W = this.width;
    const lanes = Object.entries(LANES);
    const h = lanes.length * LANE_H + 26;
    const strip = svg('svg', { class: 'timeline-svg', viewBox: `0 0 ${W} ${h}`, width: W, height: h, role: 'group', 'aria-label': 'Events by kind over simulated time' });
    lanes.forEach(([kind, [label, color]], i) => {
      const y = 4 + i * LANE_H;
      strip.append(
        svg('rect', { x: LEFT, y, width: W - LEFT - RIGHT, height: LANE_H - 2, fill: i % 2 ? '#f6f7f9' : '#eef0f3' }),
        svg('text', { x: LEFT - 6, y: y + LANE_H - 5, 'text-anchor': 'end', 'font-size': 11 }, label),
      );
      for (const e of this.events.filter((q) => q.lane === kind)) {
        const m = svg('rect', {
          class: 'marker',
          'data-marker': kind,
          'data-t': e.t.toFixed(3),
          x: this.x(e.t) - 3,
          y: y + 1,
          width: 6,
          height: LANE_H - 4,
          rx: 1.5,
          fill: color,
          stroke: '#222',
          'stroke-width': 0.5,
          tabindex: this.onSeek ? 0 : null,
          role: this.onSeek ? 'button' : null,
          'aria-label': `${label.replace(/s$/, '')} at ${e.t.toFixed(1)} s${e.text ? `: ${e.text}` : ''}`,
        }, svg('title', {}, `${e.t.toFixed(2)} s — ${e.text || e.kind}`));
        if (this.onSeek) {
          m.addEventListener('click', (ev) => {
            ev.stopPropagation();
            this.onSeek(e.t);
          });
          m.addEventListener('keydown', (ev) => {
            if (ev.key === 'Enter' || ev.key === ' ') {
              ev.preventDefault();
              this.onSeek(e.t);
            }
          });
        }
        strip.append(m);
      }
    });
    const y0 = lanes.length * LANE_H + 4;
    for (const t of ticks) strip.append(svg('line', { x1: this.x(t), x2: this.x(t), y1: y0, y2: y0 + 4, stroke: '#888' }), svg('text', { x: this.x(t), y: y0 + 15, 'text-anchor': 'middle', 'font-size': 11 }, `${t}`));
    strip.append(svg('text', { x: LEFT - 6, y: y0 + 15, 'text-anchor': 'end', 'font-size': 11, fill: '#555' }, 'time, s'));
    if (this.limit) {
      const lx = this.limit <= this.tMax ? this.x(this.limit) : null;
      if (lx) strip.append(svg('line', { class: 'limit', x1: lx, x2: lx, y1: 0, y2: y0, stroke: '#b8430a', 'stroke-dasharray': '3 2' }), svg('text', { x: lx - 3, y: 11, 'text-anchor': 'end', 'font-size': 10, fill: '#b8430a' }, `limit ${this.limit} s`));
      else strip.append(svg('text', { class: 'limit', x: W - RIGHT, y: 11, 'text-anchor': 'end', 'font-size': 10, fill: '#b8430a' }, `limit ${this.limit} s →`));
    }
    const cursor = svg('line', { id: 'timeline-cursor', 'data-t': this.cursor.toFixed(3), x1: this.x(this.cursor), x2: this.x(this.cursor), y1: 0, y2: y0, stroke: '#1d2125', 'stroke-width': 1.5 });
    strip.append(cursor);
    this.cursorLines = [cursor];
    if (this.onSeek) strip.addEventListener('click', (ev) => this.onSeek(this.tAt(ev.clientX, strip)));
    this.strip.replaceChildren(strip);

    const s = this.samples;
    const total = s.length ? s[s.length - 1].total : 0;
    this.plots.replaceChildren(
      this.plot('dist', 'to goal, m', [{ key: 'dist', color: COLORS.ugv }]),
      this.plot('speed', 'speed, m/s', [{ key: 'speed', color: COLORS.ugv }]),
      this.plot('victims', `victims (${total})`, [{ key: 'detected', color: COLORS.victim, label: 'detected' }, { key: 'reached', color: COLORS.tagged, label: 'reached' }], { yMax: Math.max(1, total), step: true }),
    );
  }

  plot(id, title, series, opts = {}) {
    const W = this.width;
    const s = this.samples;
    const vals = series.flatMap((q) => s.map((p) => p[q.key])).filter(Number.isFinite);
    const hi = opts.yMax ?? Math.max(0.01, ...vals) * 1.1;
    const top = 6;
    const y0 = PLOT_H - 6;
    const y = (v) => y0 - (v / hi) * (y0 - top);
    const g = svg('svg', { class: 'timeline-plot', 'data-plot': id, viewBox: `0 0 ${W} ${PLOT_H}`, width: W, height: PLOT_H, role: 'img', 'aria-label': `${title} over simulated time` });
    g.append(
      svg('rect', { x: LEFT, y: top, width: W - LEFT - RIGHT, height: y0 - top, fill: '#fbfbfc', stroke: '#e3e6ea' }),
      svg('text', { x: LEFT - 6, y: top + 10, 'text-anchor': 'end', 'font-size': 11 }, title),
      vals.length ? svg('text', { x: LEFT - 6, y: top + 24, 'text-anchor': 'end', 'font-size': 10, fill: '#777' }, `max ${opts.yMax ?? Math.max(...vals).toFixed(2)}`) : null,
    );
    for (const q of series) {
      let d = '';
      let pen = false;
      for (const p of s) {
        const v = p[q.key];
        if (!Number.isFinite(v)) {
          pen = false;
          continue;
        }
        if (opts.step && pen) d += ` H${this.x(p.t).toFixed(1)}`;
        d += `${pen ? ' L' : ' M'}${this.x(p.t).toFixed(1)},${y(v).toFixed(1)}`;
        pen = true;
      }
      if (d) g.append(svg('path', { d, fill: 'none', stroke: q.color, 'stroke-width': 1.5, 'data-series': q.key }));
    }
    if (series.some((q) => q.label)) {
      let lx = W - RIGHT - 150;
      for (const q of series.filter((r) => r.label)) {
        g.append(svg('rect', { x: lx, y: top + 3, width: 10, height: 3, fill: q.color }), svg('text', { x: lx + 14, y: top + 9, 'font-size': 10 }, q.label));
        lx += 70;
      }
    }
    const cursor = svg('line', { x1: this.x(this.cursor), x2: this.x(this.cursor), y1: top, y2: y0, stroke: '#1d2125' });
    g.append(cursor);
    this.cursorLines.push(cursor);
    const read = (ev) => {
      const t = this.tAt(ev.clientX, g);
      let best = null;
      for (const p of s) if (!best || Math.abs(p.t - t) < Math.abs(best.t - t)) best = p;
      if (!best) return;
      const f = (v, d) => (Number.isFinite(v) ? v.toFixed(d) : '–');
      this.readout.textContent = `at ${best.t.toFixed(1)} s: next goal ${f(best.dist, 2)} m away, UGV ${f(best.speed, 3)} m/s, victims detected ${best.detected}/${best.total}, reached ${best.reached}/${best.total}`;
    };
    g.addEventListener('mousemove', read);
    if (this.onSeek) g.addEventListener('click', (ev) => this.onSeek(this.tAt(ev.clientX, g)));
    return g;
  }
}
