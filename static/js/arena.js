// Top-down arena view on a <canvas>, drawn at the arena's true scale (one metre is the
// same number of pixels along x and y; +y points up, as in the simulation's world frame).
//
// What it draws, back to front: floor and walls, the occupancy grid of a SLAM robot or
// an explorer (optional overlay; an explorer's with its seen floor, frontiers and fused
// victim estimates), obstacles (rocks as rough convex outlines of the spec's footprint, boxes such
// as the take-off pad as rectangles), the UAV's planned coverage path (one-UAV teams),
// victims (green until tagged by the UAV, then vermillion; a check mark once the UGV
// reached them; the 0.25 m reach radius dashed), reported victim positions (×), then for
// every UGV of the frame its path, target (for several drone-guided UGVs: the victim it
// claimed) and detour point and its body with its heading, for every UAV its path (the
// strip it flies), camera footprint and body, and radio messages as pulses flying from
// sender to receivers. In a team of several robots each robot has its own shade of its
// kind's colour and is labelled with its robot name (`robots.js`).
//
// The view zooms (mouse wheel, the + and − buttons of `zoomControls()`) about the pointer
// and pans (drag); a double click or "Fit" shows the whole arena again. The zoom factor is
// mirrored as `data-zoom` on the canvas, the world point at its centre (m) as
// `data-view-center` ("x,y") and the scale (canvas pixels per metre) as `data-px-per-m`.
//
// For tests and tools the last drawn poses of UAV 0 and UGV 0 are mirrored on the canvas
// as data attributes (`data-uav-x`, `data-uav-y`, `data-uav-battery` (each UAV's state of
// charge, 0–1, in id order), `data-ugv-x`, `data-ugv-y`, `data-t`,
// `data-frames`), what the map overlay shows (`data-grid-known`, `data-seen-cells`,
// `data-frontier-cells`, `data-estimates`), the names of the robots drawn as
// `data-robots`, and each robot drawn is an element with `data-robot` in the optional `RobotKey`.

import { COLORS } from './util.js';
import { isFleetFrame, robotsOf, withAlpha } from './robots.js';

/** Rock outline at scale 1, normalised to its half-extents (0.0665 × 0.0555 m). */
const ROCK_OUTLINE = [
  [1, 0.2], [0.7, 0.9], [0, 1], [-0.6, 0.85], [-1, 0.1], [-0.8, -0.7], [-0.1, -1], [0.6, -0.8],
];
const ROCK_HALF = [0.0665, 0.0555];
/** UGV body incl. tracks, m (SPEC §5: 0.114 long, tracks 0.0792 apart). */
const UGV_LEN = 0.114;
const UGV_WID = 0.0792 + 0.02;
const VICTIM_R = 0.075;
const REACH_R = 0.25;
const MARGIN_M = 0.25;
const RADIO_MS = 900;

/** Arena bounds [xmin, xmax, ymin, ymax] of a scenario. */
export function arenaBounds(scenario) {
  const [cx, cy] = scenario.arena.center;
  const [sx, sy] = scenario.arena.size;
  return [cx - sx / 2, cx + sx / 2, cy - sy / 2, cy + sy / 2];
}

/** The map overlay's toggle label for a frame's grid (an explorer's has more layers). */
export function overlayLabel(grid) {
  return grid && grid.explorer
    ? 'Explorer map overlay: occupancy, seen floor (blue), frontiers (green), victim estimates (rings, 2σ)'
    : 'SLAM occupancy grid overlay';
}

/**
 * The whole grid after a recorded grid frame `g` over `prev` (the grid as of the previous
 * grid frame, or null): a whole grid is itself; a large grid's patch (`patch: true`,
 * `tiles` of changed cells, docs/recordings.md#grids) is written over a copy of `prev`
 * (over an unknown grid when there is none, or it has another shape). Never mutates its
 * arguments.
 */
export function applyGrid(prev, g) {
  if (!g || !g.patch) return g;
  const n = g.n;
  const fits = prev && !prev.patch && prev.n === n && prev.cells.length === n * n;
  const cells = fits ? prev.cells.slice() : new Array(n * n).fill(-1);
  const hadSeen = fits && prev.explorer && prev.explorer.seen.length === n * n;
  const seen = g.explorer ? (hadSeen ? prev.explorer.seen.slice() : new Array(n * n).fill(0)) : null;
  for (const t of g.tiles || []) {
    if (t.i0 + t.ni > n || t.j0 + t.nj > n || t.cells.length !== t.ni * t.nj) continue;
    for (let a = 0; a < t.ni; a += 1) {
      const row = (t.i0 + a) * n + t.j0;
      for (let b = 0; b < t.nj; b += 1) {
        cells[row + b] = t.cells[a * t.nj + b];
        if (seen && t.seen && t.seen.length === t.cells.length) seen[row + b] = t.seen[a * t.nj + b];
      }
    }
  }
  const out = { n, bounds: g.bounds, cells };
  if (g.explorer) out.explorer = { ...g.explorer, seen, frontiers: patchFrontiers(prev, g, fits) };
  return out;
}

/** The cell [i, j] of an n × n grid over `bounds` whose square holds point `p` (clamped). */
function cellOf(n, [x0, x1, y0, y1], [x, y]) {
  const at = (v, lo, hi) => Math.min(n - 1, Math.max(0, Math.floor(((v - lo) / (hi - lo)) * n)));
  return [at(x, x0, x1), at(y, y0, y1)];
}

/**
 * The frontiers after patch `g` over `prev`: each tile's frontiers replace those within its
 * square, the rest are kept, in row-major cell order (a patch of an older recording carried
 * the whole list, which replaces them).
 */
function patchFrontiers(prev, g, fits) {
  if (g.explorer.frontiers && g.explorer.frontiers.length) return g.explorer.frontiers;
  const kept = fits && prev.explorer ? prev.explorer.frontiers || [] : [];
  const tiles = (g.tiles || []).filter((t) => t.i0 + t.ni <= g.n && t.j0 + t.nj <= g.n);
  if (!tiles.length) return kept;
  const inside = (t, [i, j]) => i >= t.i0 && i < t.i0 + t.ni && j >= t.j0 && j < t.j0 + t.nj;
  const out = kept.filter((p) => !tiles.some((t) => inside(t, cellOf(g.n, g.bounds, p))));
  for (const t of tiles) out.push(...(t.frontiers || []));
  const key = (p) => {
    const [i, j] = cellOf(g.n, g.bounds, p);
    return i * g.n + j;
  };
  return out.sort((a, b) => key(a) - key(b));
}

/**
 * The whole grid at any grid frame of a replay whose large grids are recorded as patches:
 * `at(k)` (k a frame index holding a grid) applies the grid frames in order from the last
 * one asked for (or from the start when going back), so playing forward costs one patch
 * per grid frame.
 */
export class GridHistory {
  constructor(frames) {
    this.frames = frames;
    this.k = -1;
    this.grid = null;
  }

  at(k) {
    if (k < 0) return null;
    if (!this.frames[k].grid.patch) {
      this.k = k;
      this.grid = this.frames[k].grid;
      return this.grid;
    }
    if (k < this.k) {
      this.k = -1;
      this.grid = null;
    }
    // Start from the last whole grid at or before k when it is later than where we are.
    let from = this.k + 1;
    for (let i = k; i >= from; i -= 1) {
      const g = this.frames[i].grid;
      if (g && !g.patch) {
        from = i;
        break;
      }
    }
    for (let i = from; i <= k; i += 1) {
      const g = this.frames[i].grid;
      if (g) this.grid = applyGrid(this.grid, g);
    }
    this.k = k;
    return this.grid;
  }
}

/** A canvas that shows one scenario and, optionally, the live state of a mission. */
export class ArenaView {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {{maxHeightPx?: number, compact?: boolean, robotKey?: import('./robots.js').RobotKey}} opts
   *   compact: a small preview without labels or scale bar; robotKey: the list of the
   *   robots drawn, updated with every frame.
   */
  constructor(canvas, opts = {}) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.opts = opts;
    this.scenario = null;
    this.frame = null;
    /** Path so far of each robot, by robot name: [[x, y], …]. */
    this.paths = new Map();
    this.key = opts.robotKey || null;
    this.grid = null;
    this.showGrid = true;
    this.reports = [];
    this.pulses = [];
    this.framesDrawn = 0;
    this.animating = false;
    /** Zoom factor (1: the whole arena) and the world point at the canvas centre (null: the arena's). */
    this.zoom = 1;
    this.center = null;
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(canvas.parentElement);
    if (!opts.compact && !opts.static) this.enableZoomPan();
  }

  /** Wheel zoom about the pointer, drag to pan, double click to fit. */
  enableZoomPan() {
    const c = this.canvas;
    c.style.touchAction = 'none';
    c.addEventListener('wheel', (ev) => {
      if (!this.scenario) return;
      ev.preventDefault();
      const r = c.getBoundingClientRect();
      this.zoomBy(ev.deltaY < 0 ? 1.25 : 0.8, ((ev.clientX - r.left) / r.width) * c.width, ((ev.clientY - r.top) / r.height) * c.height);
    }, { passive: false });
    let drag = null;
    c.addEventListener('pointerdown', (ev) => {
      if (!this.scenario || ev.button !== 0) return;
      drag = { x: ev.clientX, y: ev.clientY, center: this.viewCenter() };
      c.setPointerCapture(ev.pointerId);
    });
    c.addEventListener('pointermove', (ev) => {
      if (!drag || this.zoom <= 1) return;
      const r = c.getBoundingClientRect();
      const k = this.pxPerM / (c.width / r.width);
      this.center = [drag.center[0] - (ev.clientX - drag.x) / k, drag.center[1] + (ev.clientY - drag.y) / k];
      this.applyView();
      this.draw();
    });
    const end = () => { drag = null; };
    c.addEventListener('pointerup', end);
    c.addEventListener('pointercancel', end);
    c.addEventListener('dblclick', () => this.fit());
  }

  /** The world point at the canvas centre. */
  viewCenter() {
    if (this.center) return this.center;
    const [xmin, xmax, ymin, ymax] = arenaBounds(this.scenario);
    return [(xmin + xmax) / 2, (ymin + ymax) / 2];
  }

  /** Zoom by `factor` keeping the world point under canvas pixel (px, py) in place. */
  zoomBy(factor, px = this.canvas.width / 2, py = this.canvas.height / 2) {
    if (!this.scenario || !this.basePxPerM) return;
    const before = [this.origin[0] + px / this.pxPerM, this.origin[1] - py / this.pxPerM];
    this.zoom = Math.max(1, Math.min(16, this.zoom * factor));
    if (this.zoom === 1) {
      this.center = null;
    } else {
      const k = this.basePxPerM * this.zoom;
      this.center = [before[0] - px / k + this.canvas.width / 2 / k, before[1] + py / k - this.canvas.height / 2 / k];
    }
    this.applyView();
    this.draw();
  }

  /** The whole arena again. */
  fit() {
    this.zoom = 1;
    this.center = null;
    this.applyView();
    this.draw();
  }

  /** Buttons: zoom in, zoom out, fit. */
  zoomControls() {
    const b = (text, label, fn) => {
      const e = document.createElement('button');
      e.type = 'button';
      e.textContent = text;
      e.title = label;
      e.setAttribute('aria-label', label);
      e.addEventListener('click', fn);
      return e;
    };
    const box = document.createElement('div');
    box.className = 'zoom-controls';
    box.append(b('+', 'Zoom in', () => this.zoomBy(1.5)), b('−', 'Zoom out', () => this.zoomBy(1 / 1.5)), b('Fit', 'Show the whole arena', () => this.fit()));
    const hint = document.createElement('span');
    hint.className = 'small muted';
    hint.textContent = 'wheel to zoom, drag to pan, double click to fit';
    box.append(hint);
    return box;
  }

  /** Scale and origin from the base fit, the zoom and the view centre. */
  applyView() {
    this.pxPerM = this.basePxPerM * this.zoom;
    const [cx, cy] = this.viewCenter();
    this.origin = [cx - this.canvas.width / 2 / this.pxPerM, cy + this.canvas.height / 2 / this.pxPerM];
    this.canvas.dataset.zoom = this.zoom.toFixed(3);
    // The view for tests and tools: the world point at the canvas centre, m, and the scale.
    this.canvas.dataset.viewCenter = `${cx.toFixed(4)},${cy.toFixed(4)}`;
    this.canvas.dataset.pxPerM = this.pxPerM.toFixed(6);
  }

  /** Stop observing the layout (call when the page goes away). */
  destroy() {
    this.resizeObserver.disconnect();
    this.pulses = [];
  }

  /** Show a scenario (resets everything mission-specific). */
  setScenario(scenario) {
    this.scenario = scenario;
    this.clearMission();
    this.resize();
  }

  /** Forget paths, grid, reports and the current frame. */
  clearMission() {
    this.frame = null;
    this.paths = new Map();
    this.grid = null;
    this.reports = [];
    this.pulses = [];
    this.framesDrawn = 0;
    if (this.key) this.key.clear();
  }

  /** The drawn path of robot `name` (created empty). */
  pathOf(name) {
    let p = this.paths.get(name);
    if (!p) {
      p = [];
      this.paths.set(name, p);
    }
    return p;
  }

  /** Add every robot's pose of `frame` to the drawn paths, without redrawing. */
  appendPaths(frame) {
    for (const r of robotsOf(frame)) this.pathOf(r.name).push(r.pose.position.slice(0, 2));
  }

  /**
   * Show a frame. `appendPath` adds its poses to the drawn paths (live view); the replay
   * rebuilds paths itself with `setPaths`.
   */
  setFrame(frame, appendPath = true) {
    this.frame = frame;
    if (appendPath) {
      for (const r of robotsOf(frame)) pushPoint(this.pathOf(r.name), r.pose.position);
    }
    if (frame.grid) this.grid = applyGrid(this.grid, frame.grid);
    this.framesDrawn += 1;
    this.draw();
  }

  /** Replace the drawn paths (replay scrubbing): a Map from robot name to its points. */
  setPaths(paths) {
    this.paths = paths;
  }

  /** Remember a reported victim position (drawn as ×). */
  addReport(position) {
    this.reports.push(position);
  }

  /**
   * Animate a radio message from its sender (`robot`, else UAV 0) to the UGVs that hear
   * it: UGV 0 in the study's teams; with several UGVs every UGV but the sender (a still
   * link instead of a moving dot when the viewer asked for reduced motion).
   */
  radio(text, robot) {
    const f = this.frame;
    if (!f || !f.ugv) return;
    const robots = robotsOf(f);
    const sender = robots.find((r) => r.name === robot) || robots.find((r) => r.name === 'uav') || robots.find((r) => r.name === 'ugv');
    const receivers = isFleetFrame(f) ? robots.filter((r) => r.kind === 'ugv' && r !== sender) : robots.filter((r) => r.name === 'ugv');
    const still = !!(window.matchMedia && window.matchMedia('(prefers-reduced-motion: reduce)').matches);
    const from = sender.pose.position.slice(0, 2);
    for (const r of receivers) this.pulses.push({ from, to: r.pose.position.slice(0, 2), start: performance.now(), text, still });
    this.animate();
  }

  animate() {
    if (this.animating) return;
    this.animating = true;
    const tick = () => {
      this.draw();
      if (this.pulses.length) {
        requestAnimationFrame(tick);
      } else {
        this.animating = false;
      }
    };
    requestAnimationFrame(tick);
  }

  resize() {
    if (!this.scenario) return;
    const [xmin, xmax, ymin, ymax] = arenaBounds(this.scenario);
    const wM = xmax - xmin + 2 * MARGIN_M;
    const hM = ymax - ymin + 2 * MARGIN_M;
    const parentW = this.canvas.parentElement.clientWidth || 300;
    const maxH = this.opts.maxHeightPx || window.innerHeight * 0.8;
    let cssW = parentW;
    if (cssW * (hM / wM) > maxH) cssW = maxH * (wM / hM);
    cssW = Math.max(120, Math.floor(cssW));
    const cssH = Math.floor(cssW * (hM / wM));
    const dpr = window.devicePixelRatio || 1;
    this.canvas.style.width = `${cssW}px`;
    this.canvas.style.height = `${cssH}px`;
    this.canvas.width = Math.round(cssW * dpr);
    this.canvas.height = Math.round(cssH * dpr);
    this.basePxPerM = (cssW / wM) * dpr;
    this.dpr = dpr;
    this.applyView();
    this.draw();
  }

  /** World (x, y) → canvas pixels. */
  px(x, y) {
    return [(x - this.origin[0]) * this.pxPerM, (this.origin[1] - y) * this.pxPerM];
  }

  draw() {
    const s = this.scenario;
    if (!s || !this.pxPerM) return;
    const ctx = this.ctx;
    const k = this.pxPerM;
    const lw = this.dpr;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    ctx.fillStyle = '#1b1d20';
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);

    // Floor and walls.
    const [xmin, xmax, ymin, ymax] = arenaBounds(s);
    const [fx, fy] = this.px(xmin, ymax);
    ctx.fillStyle = '#3b3e42';
    ctx.fillRect(fx, fy, (xmax - xmin) * k, (ymax - ymin) * k);
    this.drawMetreGrid(xmin, xmax, ymin, ymax);
    if (this.showGrid && this.grid) this.drawOccupancy(this.grid);
    this.mirrorBelief(this.showGrid ? this.grid : null);
    ctx.strokeStyle = '#d7d9dc';
    ctx.lineWidth = Math.max(3 * lw, (s.arena.wall_thickness || 0.01) * k);
    ctx.strokeRect(fx, fy, (xmax - xmin) * k, (ymax - ymin) * k);

    // Obstacles.
    for (const o of s.obstacles || []) {
      if (o.kind === 'rock') this.drawRock(o);
      else if (o.kind === 'box') this.drawBox(o);
    }

    // Planned UAV coverage path (the scenario's one-UAV path: several UAVs split it into
    // strips, which their paths show).
    const f = this.frame;
    const several = isFleetFrame(f);
    const oneUav = !f || (f.uav && !(f.other_uavs || []).length);
    if (oneUav && s.uav_waypoints && !this.opts.compact) {
      ctx.setLineDash([4 * lw, 6 * lw]);
      ctx.strokeStyle = 'rgba(86,180,233,0.35)';
      ctx.lineWidth = lw;
      this.polyline(s.uav_waypoints);
      ctx.setLineDash([]);
    }

    // Victims.
    const vstate = new Map((f ? f.victims : []).map((v) => [v.id, v]));
    for (const v of s.victims || []) this.drawVictim(v, vstate.get(v.id));
    for (const r of this.reports) this.drawCross(r, COLORS.tagged, 0.05);

    // Before the first frame: the robots at their start poses.
    const robots = f ? robotsOf(f) : this.startRobots();
    const ugvs = robots.filter((r) => r.kind === 'ugv');
    const uavs = robots.filter((r) => r.kind === 'uav');

    // UGVs: path, target (the claim), detour, body.
    for (const r of ugvs) this.drawGroundRobot(r, several);
    const ugv0 = ugvs.find((r) => r.index === 0);
    if (ugv0) {
      this.canvas.dataset.ugvX = ugv0.pose.position[0].toFixed(3);
      this.canvas.dataset.ugvY = ugv0.pose.position[1].toFixed(3);
    }

    // UAVs: path (the strip each flies), footprint, body.
    for (const r of uavs) this.drawAerialRobot(r, several, oneUav);
    if (uavs.some((r) => r.index === 0)) {
      const p = uavs.find((r) => r.index === 0).pose.position;
      this.canvas.dataset.uavX = p[0].toFixed(3);
      this.canvas.dataset.uavY = p[1].toFixed(3);
    } else {
      delete this.canvas.dataset.uavX;
      delete this.canvas.dataset.uavY;
    }
    // Every UAV's state of charge as drawn, in id order (absent: unlimited batteries).
    const socs = uavs.filter((r) => Number.isFinite(r.pose.battery)).map((r) => r.pose.battery.toFixed(3));
    if (socs.length) this.canvas.dataset.uavBattery = socs.join(' ');
    else delete this.canvas.dataset.uavBattery;
    if (f) {
      this.canvas.dataset.robots = robots.map((r) => r.name).join(' ');
      if (this.key) this.key.update(robots, several);
    } else {
      delete this.canvas.dataset.robots;
    }

    this.drawPulses();
    if (!this.opts.compact) this.drawScaleBar();
    if (f) this.canvas.dataset.t = f.t.toFixed(3);
    this.canvas.dataset.frames = String(this.framesDrawn);
  }

  /** UGV 0 and UAV 0 at the scenario's start poses, as robots (no frame yet). */
  startRobots() {
    const s = this.scenario;
    const out = [];
    if (s.uav_start && !this.opts.hideUavAtStart) {
      out.push({ name: 'uav', kind: 'uav', index: 0, color: COLORS.uav, pose: { position: s.uav_start.position, rpy: [0, 0, s.uav_start.yaw || 0] } });
    }
    if (s.ugv_start) out.push({ name: 'ugv', kind: 'ugv', index: 0, color: COLORS.ugv, pose: { position: s.ugv_start.position, yaw: s.ugv_start.yaw || 0 } });
    return out;
  }

  /** One UGV: its path, its target and detour point, its body; labelled in a fleet. */
  drawGroundRobot(r, labelled) {
    const ctx = this.ctx;
    const ugv = r.pose;
    ctx.strokeStyle = r.color;
    ctx.lineWidth = 2 * this.dpr;
    this.polyline(this.paths.get(r.name));
    if (ugv.target) {
      // In a fleet the link has the robot's colour: whose claim it is.
      this.dashedLink(ugv.position, ugv.target, labelled ? r.color : COLORS.target);
      this.drawTarget(ugv.target);
    }
    if (ugv.detour) {
      this.dashedLink(ugv.position, ugv.detour, COLORS.detour);
      this.drawDiamond(ugv.detour, COLORS.detour);
    }
    this.drawUgv(ugv.position, ugv.yaw || 0, r.color);
    if (labelled) this.drawLabel(ugv.position, r.name, r.color);
  }

  /** One UAV: its path (its strip), camera footprint, current waypoint, body. */
  drawAerialRobot(r, labelled, oneUav) {
    const ctx = this.ctx;
    const s = this.scenario;
    const uav = r.pose;
    ctx.strokeStyle = r.color;
    ctx.lineWidth = 2 * this.dpr;
    this.polyline(this.paths.get(r.name));
    const yaw = uav.rpy ? uav.rpy[2] : 0;
    if (uav.footprint_half) this.drawFootprint(uav.position, yaw, uav.footprint_half, r.color);
    // The waypoint index refers to the scenario's path only when one UAV flies it.
    if (this.frame && oneUav && s.uav_waypoints && Number.isInteger(uav.waypoint) && s.uav_waypoints[uav.waypoint]) {
      this.drawCross(s.uav_waypoints[uav.waypoint], COLORS.uav, 0.06);
    }
    this.drawUav(uav.position, yaw, r.color);
    if (labelled) this.drawLabel(uav.position, r.name, r.color);
    if (Number.isFinite(uav.battery)) this.drawBattery(uav.position, uav.battery, uav.state);
  }

  /** A UAV's battery under it: a bar filled to its state of charge, and the percentage
   * (with its phase while it is off its path: returning, swapping, …). */
  drawBattery(p, soc, state) {
    const ctx = this.ctx;
    const d = this.dpr;
    const [x, y] = this.px(p[0], p[1]);
    const w = 26 * d;
    const h = 5 * d;
    const left = x - w / 2;
    const top = y + 10 * d;
    ctx.fillStyle = 'rgba(0,0,0,0.6)';
    ctx.fillRect(left - d, top - d, w + 2 * d, h + 2 * d);
    ctx.fillStyle = soc > 0.5 ? '#3CB44B' : soc > 0.25 ? '#F2B233' : '#E6194B';
    ctx.fillRect(left, top, w * Math.max(0, Math.min(1, soc)), h);
    const phase = ['returning', 'landing', 'swapping', 'taking_off', 'resuming', 'landed'].includes(state) ? ` ${state.replace('_', ' ')}` : '';
    const text = `${Math.round(soc * 100)} %${phase}`;
    ctx.font = `${10 * d}px system-ui, sans-serif`;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    ctx.lineWidth = 3 * d;
    ctx.strokeStyle = 'rgba(0,0,0,0.8)';
    ctx.strokeText(text, x, top + h + 2 * d);
    ctx.fillStyle = '#fff';
    ctx.fillText(text, x, top + h + 2 * d);
  }

  /** A robot's name beside it, dark-outlined so it reads on any floor. */
  drawLabel(p, text, color) {
    const ctx = this.ctx;
    const [x, y] = this.px(p[0], p[1]);
    const d = this.dpr;
    ctx.font = `600 ${11 * d}px system-ui, sans-serif`;
    ctx.textAlign = 'left';
    ctx.textBaseline = 'bottom';
    ctx.lineWidth = 3 * d;
    ctx.strokeStyle = 'rgba(0,0,0,0.8)';
    ctx.strokeText(text, x + 9 * d, y - 7 * d);
    ctx.fillStyle = color;
    ctx.fillText(text, x + 9 * d, y - 7 * d);
  }

  drawMetreGrid(xmin, xmax, ymin, ymax) {
    const ctx = this.ctx;
    ctx.strokeStyle = 'rgba(255,255,255,0.06)';
    ctx.lineWidth = this.dpr;
    ctx.beginPath();
    for (let x = Math.ceil(xmin); x <= xmax; x += 1) {
      const [a, b] = this.px(x, ymin);
      const [, d] = this.px(x, ymax);
      ctx.moveTo(a, b);
      ctx.lineTo(a, d);
    }
    for (let y = Math.ceil(ymin); y <= ymax; y += 1) {
      const [a, b] = this.px(xmin, y);
      const [c] = this.px(xmax, y);
      ctx.moveTo(a, b);
      ctx.lineTo(c, b);
    }
    ctx.stroke();
    if (this.opts.compact) return;
    ctx.fillStyle = '#9aa0a6';
    ctx.font = `${11 * this.dpr}px system-ui, sans-serif`;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    for (let x = Math.ceil(xmin); x <= xmax; x += 1) {
      const [a, b] = this.px(x, ymin);
      ctx.fillText(`${x}`, a, b + 6 * this.dpr);
    }
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (let y = Math.ceil(ymin); y <= ymax; y += 1) {
      const [a, b] = this.px(xmin, y);
      ctx.fillText(`${y}`, a - 6 * this.dpr, b);
    }
  }

  drawOccupancy(g) {
    const ctx = this.ctx;
    const [gx0, gx1, gy0, gy1] = g.bounds;
    const cw = (gx1 - gx0) / g.n;
    const ch = (gy1 - gy0) / g.n;
    for (let i = 0; i < g.n; i += 1) {
      for (let j = 0; j < g.n; j += 1) {
        const v = g.cells[i * g.n + j];
        if (!(v >= 0)) continue; // unknown: leave the floor visible
        const [x, y] = this.px(gx0 + i * cw, gy0 + (j + 1) * ch);
        ctx.fillStyle =
          v > 0.6
            ? `rgba(204,121,167,${0.35 + 0.5 * v})`
            : `rgba(240,240,240,${0.04 + 0.14 * (1 - v)})`;
        ctx.fillRect(x, y, cw * this.pxPerM + 0.5, ch * this.pxPerM + 0.5);
      }
    }
    if (g.explorer) this.drawExplorerLayers(g);
  }

  /**
   * An explorer's belief beside its grid (`grid.explorer`): the floor its camera has seen
   * tinted sky blue, frontier cells as bluish-green squares, fused victim estimates as
   * rings of radius 2σ (grey until believed, vermillion once believed, green once
   * visited) with their sightings.
   */
  drawExplorerLayers(g) {
    const b = g.explorer;
    const ctx = this.ctx;
    const [gx0, gx1, gy0, gy1] = g.bounds;
    const cw = (gx1 - gx0) / g.n;
    const ch = (gy1 - gy0) / g.n;
    ctx.fillStyle = 'rgba(86,180,233,0.22)';
    for (let i = 0; i < g.n; i += 1) {
      for (let j = 0; j < g.n; j += 1) {
        if (!b.seen[i * g.n + j]) continue;
        const [x, y] = this.px(gx0 + i * cw, gy0 + (j + 1) * ch);
        ctx.fillRect(x, y, cw * this.pxPerM + 0.5, ch * this.pxPerM + 0.5);
      }
    }
    ctx.fillStyle = 'rgba(0,158,115,0.9)';
    for (const [fx, fy] of b.frontiers) {
      const [x, y] = this.px(fx - cw / 2, fy + ch / 2);
      ctx.fillRect(x, y, Math.max(2 * this.dpr, cw * this.pxPerM), Math.max(2 * this.dpr, ch * this.pxPerM));
    }
    for (const e of b.estimates) {
      const [x, y] = this.px(e.position[0], e.position[1]);
      ctx.strokeStyle = e.visited ? '#009e73' : e.confirmed ? '#d55e00' : '#a0a0a0';
      ctx.lineWidth = 2 * this.dpr;
      ctx.setLineDash([4 * this.dpr, 3 * this.dpr]);
      ctx.beginPath();
      ctx.arc(x, y, Math.max(4 * this.dpr, 2 * e.sigma_m * this.pxPerM), 0, 2 * Math.PI);
      ctx.stroke();
      ctx.setLineDash([]);
      if (!this.opts.compact) {
        ctx.fillStyle = ctx.strokeStyle;
        ctx.font = `${11 * this.dpr}px sans-serif`;
        ctx.fillText(`${e.sightings}×`, x + 6 * this.dpr, y - 6 * this.dpr);
      }
    }
  }

  /**
   * Mirror what the map overlay shows as data attributes of the canvas, for tests and
   * tools: `data-grid-known` (cells with evidence), and for an explorer
   * `data-seen-cells`, `data-frontier-cells` and `data-estimates`; all absent while no
   * overlay is drawn.
   */
  mirrorBelief(g) {
    const d = this.canvas.dataset;
    if (!g) {
      for (const k of ['gridKnown', 'seenCells', 'frontierCells', 'estimates']) delete d[k];
      return;
    }
    d.gridKnown = String(g.cells.reduce((n, v) => n + (v >= 0 ? 1 : 0), 0));
    if (g.explorer) {
      d.seenCells = String(g.explorer.seen.reduce((n, v) => n + (v ? 1 : 0), 0));
      d.frontierCells = String(g.explorer.frontiers.length);
      d.estimates = String(g.explorer.estimates.length);
    } else {
      for (const k of ['seenCells', 'frontierCells', 'estimates']) delete d[k];
    }
  }

  drawRock(o) {
    const ctx = this.ctx;
    const sc = o.scale || 1;
    const yaw = o.yaw || 0;
    const c = Math.cos(yaw);
    const sn = Math.sin(yaw);
    ctx.beginPath();
    ROCK_OUTLINE.forEach(([u, v], idx) => {
      const lx = u * ROCK_HALF[0] * sc;
      const ly = v * ROCK_HALF[1] * sc;
      const [x, y] = this.px(o.position[0] + c * lx - sn * ly, o.position[1] + sn * lx + c * ly);
      if (idx === 0) ctx.moveTo(x, y);
      else ctx.lineTo(x, y);
    });
    ctx.closePath();
    ctx.fillStyle = '#8d8f91';
    ctx.fill();
    ctx.strokeStyle = '#b9bbbd';
    ctx.lineWidth = this.dpr;
    ctx.stroke();
  }

  drawBox(o) {
    const ctx = this.ctx;
    const [x, y] = this.px(o.position[0], o.position[1]);
    ctx.save();
    ctx.translate(x, y);
    ctx.rotate(-(o.yaw || 0));
    const w = o.size[0] * this.pxPerM;
    const h = o.size[1] * this.pxPerM;
    const pad = /pad/i.test(o.name || '');
    ctx.fillStyle = pad ? 'rgba(120,130,145,0.55)' : '#7a7f85';
    ctx.fillRect(-w / 2, -h / 2, w, h);
    ctx.strokeStyle = '#c8ccd0';
    ctx.lineWidth = this.dpr;
    ctx.strokeRect(-w / 2, -h / 2, w, h);
    if (pad && !this.opts.compact) {
      ctx.fillStyle = '#e8eaed';
      ctx.font = `bold ${Math.max(10, 0.25 * this.pxPerM)}px system-ui, sans-serif`;
      ctx.textAlign = 'center';
      ctx.textBaseline = 'middle';
      ctx.fillText('H', 0, 0);
    }
    ctx.restore();
  }

  drawVictim(v, state) {
    const ctx = this.ctx;
    const [x, y] = this.px(v.position[0], v.position[1]);
    const r = Math.max(4 * this.dpr, VICTIM_R * this.pxPerM);
    if (!this.opts.compact) {
      ctx.setLineDash([3 * this.dpr, 4 * this.dpr]);
      ctx.strokeStyle = 'rgba(0,158,115,0.45)';
      ctx.lineWidth = this.dpr;
      ctx.beginPath();
      ctx.arc(x, y, REACH_R * this.pxPerM, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    const tagged = state && state.tagged;
    ctx.beginPath();
    ctx.arc(x, y, r, 0, 2 * Math.PI);
    ctx.fillStyle = tagged ? COLORS.tagged : COLORS.victim;
    ctx.fill();
    ctx.strokeStyle = tagged ? '#fff' : '#0b3d2e';
    ctx.lineWidth = (tagged ? 2 : 1) * this.dpr;
    ctx.stroke();
    if (state && state.reached) {
      ctx.strokeStyle = '#fff';
      ctx.lineWidth = 2.5 * this.dpr;
      ctx.beginPath();
      ctx.moveTo(x - r * 0.5, y);
      ctx.lineTo(x - r * 0.1, y + r * 0.45);
      ctx.lineTo(x + r * 0.55, y - r * 0.45);
      ctx.stroke();
    }
    if (!this.opts.compact) {
      ctx.fillStyle = '#e8eaed';
      ctx.font = `${11 * this.dpr}px system-ui, sans-serif`;
      ctx.textAlign = 'left';
      ctx.textBaseline = 'bottom';
      ctx.fillText(v.id, x + r + 2 * this.dpr, y - r * 0.3);
    }
  }

  drawCross(p, color, halfM) {
    const ctx = this.ctx;
    const [x, y] = this.px(p[0], p[1]);
    const h = Math.max(4 * this.dpr, halfM * this.pxPerM);
    ctx.strokeStyle = color;
    ctx.lineWidth = 2 * this.dpr;
    ctx.beginPath();
    ctx.moveTo(x - h, y - h);
    ctx.lineTo(x + h, y + h);
    ctx.moveTo(x - h, y + h);
    ctx.lineTo(x + h, y - h);
    ctx.stroke();
  }

  drawTarget(p) {
    const ctx = this.ctx;
    const [x, y] = this.px(p[0], p[1]);
    const r = 6 * this.dpr;
    ctx.strokeStyle = COLORS.target;
    ctx.lineWidth = 2 * this.dpr;
    ctx.beginPath();
    ctx.arc(x, y, r, 0, 2 * Math.PI);
    ctx.moveTo(x - 1.6 * r, y);
    ctx.lineTo(x + 1.6 * r, y);
    ctx.moveTo(x, y - 1.6 * r);
    ctx.lineTo(x, y + 1.6 * r);
    ctx.stroke();
  }

  drawDiamond(p, color) {
    const ctx = this.ctx;
    const [x, y] = this.px(p[0], p[1]);
    const r = 6 * this.dpr;
    ctx.fillStyle = color;
    ctx.beginPath();
    ctx.moveTo(x, y - r);
    ctx.lineTo(x + r, y);
    ctx.lineTo(x, y + r);
    ctx.lineTo(x - r, y);
    ctx.closePath();
    ctx.fill();
  }

  dashedLink(a, b, color) {
    const ctx = this.ctx;
    const [x0, y0] = this.px(a[0], a[1]);
    const [x1, y1] = this.px(b[0], b[1]);
    ctx.setLineDash([5 * this.dpr, 5 * this.dpr]);
    ctx.strokeStyle = color;
    ctx.lineWidth = 1.5 * this.dpr;
    ctx.beginPath();
    ctx.moveTo(x0, y0);
    ctx.lineTo(x1, y1);
    ctx.stroke();
    ctx.setLineDash([]);
  }

  drawUgv(p, yaw, color = COLORS.ugv) {
    const ctx = this.ctx;
    const [x, y] = this.px(p[0], p[1]);
    const k = this.pxPerM;
    const len = Math.max(12 * this.dpr, UGV_LEN * k);
    const wid = Math.max(9 * this.dpr, UGV_WID * k);
    ctx.save();
    ctx.translate(x, y);
    ctx.rotate(-yaw);
    ctx.fillStyle = color;
    ctx.fillRect(-len / 2, -wid / 2, len, wid);
    ctx.fillStyle = '#3a2a00';
    ctx.fillRect(-len / 2, -wid / 2, len, wid * 0.2);
    ctx.fillRect(-len / 2, wid * 0.3, len, wid * 0.2);
    // Heading arrow.
    ctx.strokeStyle = '#fff';
    ctx.fillStyle = '#fff';
    ctx.lineWidth = 2 * this.dpr;
    ctx.beginPath();
    ctx.moveTo(0, 0);
    ctx.lineTo(len * 1.1, 0);
    ctx.stroke();
    ctx.beginPath();
    ctx.moveTo(len * 1.35, 0);
    ctx.lineTo(len * 1.05, -wid * 0.3);
    ctx.lineTo(len * 1.05, wid * 0.3);
    ctx.closePath();
    ctx.fill();
    ctx.restore();
  }

  drawFootprint(p, yaw, half, color = COLORS.uav) {
    const ctx = this.ctx;
    const [x, y] = this.px(p[0], p[1]);
    ctx.save();
    ctx.translate(x, y);
    ctx.rotate(-yaw);
    const w = half[0] * 2 * this.pxPerM;
    const h = half[1] * 2 * this.pxPerM;
    ctx.fillStyle = withAlpha(color, 0.12);
    ctx.fillRect(-w / 2, -h / 2, w, h);
    ctx.strokeStyle = withAlpha(color, 0.8);
    ctx.lineWidth = this.dpr;
    ctx.strokeRect(-w / 2, -h / 2, w, h);
    ctx.restore();
  }

  drawUav(p, yaw, color = COLORS.uav) {
    const ctx = this.ctx;
    const [x, y] = this.px(p[0], p[1]);
    const arm = Math.max(8 * this.dpr, 0.15 * this.pxPerM);
    ctx.save();
    ctx.translate(x, y);
    ctx.rotate(-yaw);
    ctx.strokeStyle = color;
    ctx.lineWidth = 3 * this.dpr;
    ctx.beginPath();
    for (const a of [Math.PI / 4, (3 * Math.PI) / 4]) {
      ctx.moveTo(-Math.cos(a) * arm, -Math.sin(a) * arm);
      ctx.lineTo(Math.cos(a) * arm, Math.sin(a) * arm);
    }
    ctx.stroke();
    ctx.fillStyle = color;
    for (const a of [Math.PI / 4, (3 * Math.PI) / 4, (5 * Math.PI) / 4, (7 * Math.PI) / 4]) {
      ctx.beginPath();
      ctx.arc(Math.cos(a) * arm, Math.sin(a) * arm, arm * 0.35, 0, 2 * Math.PI);
      ctx.globalAlpha = 0.5;
      ctx.fill();
      ctx.globalAlpha = 1;
    }
    ctx.fillStyle = '#fff';
    ctx.beginPath();
    ctx.moveTo(arm * 0.6, 0);
    ctx.lineTo(-arm * 0.2, -arm * 0.25);
    ctx.lineTo(-arm * 0.2, arm * 0.25);
    ctx.closePath();
    ctx.fill();
    ctx.restore();
  }

  drawPulses() {
    const now = performance.now();
    this.pulses = this.pulses.filter((p) => now - p.start < RADIO_MS);
    const ctx = this.ctx;
    for (const p of this.pulses) {
      const u = p.still ? 1 : (now - p.start) / RADIO_MS;
      const [x0, y0] = this.px(p.from[0], p.from[1]);
      const [x1, y1] = this.px(p.to[0], p.to[1]);
      ctx.globalAlpha = 1 - u * 0.6;
      this.dashedLink(p.from, p.to, COLORS.radio);
      const x = x0 + (x1 - x0) * u;
      const y = y0 + (y1 - y0) * u;
      ctx.fillStyle = COLORS.radio;
      ctx.beginPath();
      ctx.arc(x, y, 5 * this.dpr, 0, 2 * Math.PI);
      ctx.fill();
      ctx.font = `${11 * this.dpr}px system-ui, sans-serif`;
      ctx.textAlign = 'left';
      ctx.textBaseline = 'bottom';
      ctx.fillText(`“${p.text}”`, x + 8 * this.dpr, y - 4 * this.dpr);
      ctx.globalAlpha = 1;
    }
  }

  drawScaleBar() {
    const ctx = this.ctx;
    const [xmin, , , ymax] = arenaBounds(this.scenario);
    const [x, y] = this.px(xmin + 0.1, ymax + MARGIN_M * 0.5);
    const len = this.pxPerM;
    ctx.strokeStyle = '#e8eaed';
    ctx.fillStyle = '#e8eaed';
    ctx.lineWidth = 2 * this.dpr;
    ctx.beginPath();
    ctx.moveTo(x, y);
    ctx.lineTo(x + len, y);
    ctx.moveTo(x, y - 4 * this.dpr);
    ctx.lineTo(x, y + 4 * this.dpr);
    ctx.moveTo(x + len, y - 4 * this.dpr);
    ctx.lineTo(x + len, y + 4 * this.dpr);
    ctx.stroke();
    ctx.font = `${11 * this.dpr}px system-ui, sans-serif`;
    ctx.textAlign = 'left';
    ctx.textBaseline = 'middle';
    ctx.fillText('1 m', x + len + 6 * this.dpr, y);
  }

  polyline(points) {
    if (!points || points.length < 2) return;
    const ctx = this.ctx;
    ctx.beginPath();
    points.forEach((p, i) => {
      const [x, y] = this.px(p[0], p[1]);
      if (i === 0) ctx.moveTo(x, y);
      else ctx.lineTo(x, y);
    });
    ctx.stroke();
  }
}

/** Append a pose to a path unless it is within 5 mm of the last point (keeps paths short). */
export function pushPoint(path, p) {
  const last = path[path.length - 1];
  if (!last || Math.hypot(last[0] - p[0], last[1] - p[1]) > 0.005) path.push([p[0], p[1]]);
}
