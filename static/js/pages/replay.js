// Replay of a finished mission from its recorded frames (GET /api/missions/{id}/frames):
// play/pause, speed, a scrubber, and under the arena a timeline of the recorded events
// (markers that seek on click) with small time-series plots. The event log shows the
// recorded events (GET …/events); a mission without them falls back to events derived
// from the frames (victims reported and reached, controller state changes), and the log's
// heading says which.
//
// `#/replay/{id}?t=SECONDS` opens the replay at that simulated time.
//
// For tests: `window.sarReplay` = {id, frames, index, t, playing, trails} (trails: the
// points of each robot's drawn path, by robot name); the robots drawn are the
// `[data-robot]` items of `#robot-key`.

import { el, fmtS, missionName, shortId, DETECTOR_LABEL } from '../util.js';
import { Timeline } from '../timeline.js';
import { batchKind, get, scenarioOfMission } from '../api.js';
import { ArenaView, GridHistory, overlayLabel } from '../arena.js';
import { RobotKey, robotsOf } from '../robots.js';
import { teamLabel } from '../teams.js';
import { EventLog, StatePanel, deriveEvents, describeEvent, legend, mcapLink, resultSummary } from './common.js';


/** Mount the page for mission `arg`. */
export function mount(root, { arg: id, params }) {
  if (!id) {
    root.append(el('p', { class: 'empty' }, 'No mission selected. Pick a finished one on the ', el('a', { href: '#/missions' }, 'Missions'), ' page.'));
    return () => {};
  }
  const subtitle = el('div', { class: 'muted small' });
  const banner = el('div', { class: 'form-error', role: 'status' });
  const playBtn = el('button', { type: 'button', id: 'replay-play', class: 'primary', disabled: true }, 'Play');
  const speedSel = el(
    'select',
    { id: 'replay-speed', 'aria-label': 'Replay speed' },
    [0.5, 1, 2, 5, 10, 20, 50].map((s) => el('option', { value: s, selected: s === 5 }, `${s}×`)),
  );
  const scrub = el('input', { type: 'range', id: 'replay-scrub', min: 0, max: 0, value: 0, step: 1, 'aria-label': 'Replay position', disabled: true });
  const timeLabel = el('span', { class: 'small', style: 'font-variant-numeric:tabular-nums;min-width:9em' }, '–');
  const gridToggle = el('input', { type: 'checkbox', id: 'grid-toggle', checked: true });
  // Shown once a frame carries an occupancy grid (slam_ugv and explorer missions).
  const gridLabel = el('span', { id: 'grid-label' }, overlayLabel(null));
  const gridBar = el('div', { class: 'toolbar', hidden: true }, el('label', { for: 'grid-toggle', style: 'display:flex;gap:6px;align-items:center' }, gridToggle, gridLabel));
  const showGridBar = (grid) => {
    gridBar.hidden = false;
    gridLabel.textContent = overlayLabel(grid);
  };
  const canvas = el('canvas', { class: 'arena', id: 'replay-canvas', role: 'img', 'aria-label': 'Top-down replay of the arena' });
  const panel = new StatePanel();
  const log = new EventLog();
  const resultSlot = el('div');
  const zoomSlot = el('div');
  const robotKey = new RobotKey();
  const title = el('h1', {}, `Replay of mission ${shortId(id)}`);
  const logTitle = el('h2', { id: 'log-title' }, 'Events');
  const timeline = new Timeline({
    onSeek: (t) => {
      if (!frames.length) return;
      show(indexAt(t));
      playT = frames[state.index].t;
    },
  });

  root.append(
    el('div', { class: 'toolbar' }, el('div', { style: 'flex:1' }, title, subtitle), mcapLink(id), el('a', { class: 'btn', href: `#/live/${id}` }, 'Live view')),
    banner,
    el(
      'div',
      { class: 'live' },
      el(
        'section',
        { class: 'panel', 'aria-label': 'Arena' },
        el('div', { class: 'toolbar' }, playBtn, el('label', { for: 'replay-speed' }, 'Speed'), speedSel, scrub, timeLabel),
        gridBar,
        el('div', { class: 'canvas-wrap' }, canvas),
        zoomSlot,
        robotKey.node,
        legend(),
        timeline.node,
      ),
      el('div', { class: 'stack' }, panel.node, el('section', { class: 'panel', 'aria-label': 'Events' }, logTitle, log.node)),
    ),
    resultSlot,
  );

  // Shorter than the live view: the replay has two toolbars above the canvas.
  const view = new ArenaView(canvas, { maxHeightPx: window.innerHeight * 0.5, robotKey });
  zoomSlot.append(view.zoomControls());
  const state = { id, frames: 0, index: 0, t: 0, playing: false };
  window.sarReplay = state;
  let frames = [];
  let reports = [];
  let events = [];
  // Per robot name, its position in each frame (null where the frame has no such robot).
  let robotPts = new Map();
  let gridAt = [];
  let grids = new GridHistory([]);
  let shownIndex = -1;
  let timeLimit = 600;
  let playT = 0;
  let raf = 0;
  let lastTs = 0;
  let closed = false;

  function show(index) {
    index = Math.max(0, Math.min(frames.length - 1, index));
    const f = frames[index];
    const paths = new Map([...robotPts].map(([name, pts]) => [name, pts.slice(0, index + 1).filter(Boolean)]));
    view.setPaths(paths);
    state.trails = Object.fromEntries([...paths].map(([name, pts]) => [name, pts.length]));
    view.grid = grids.at(gridAt[index]);
    // Reported positions (×) from the result, shown from the time each was reported.
    view.reports = reports.filter((r) => r.t <= f.t).map((r) => r.position);
    view.setFrame(f, false);
    panel.atEnd = index === frames.length - 1;
    panel.update(f, timeLimit);
    timeline.setCursor(f.t);
    if (index < shownIndex) {
      log.clear();
      shownIndex = -1;
    }
    for (const e of events) if (e.index > shownIndex && e.index <= index) log.add(e.t, e.text);
    shownIndex = index;
    scrub.value = String(index);
    // The scrubber is the position in the recording: say so in time, not in percent.
    timeLabel.textContent = `${fmtS(f.t)} of ${fmtS(frames[frames.length - 1].t)} recorded`;
    scrub.setAttribute('aria-valuetext', timeLabel.textContent);
    state.index = index;
    state.t = f.t;
  }

  function indexAt(t) {
    let lo = 0;
    let hi = frames.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (frames[mid].t <= t) lo = mid;
      else hi = mid - 1;
    }
    return lo;
  }

  function tick(ts) {
    if (!state.playing || closed) return;
    const dt = lastTs ? Math.min(0.25, (ts - lastTs) / 1000) : 0;
    lastTs = ts;
    playT += dt * Number(speedSel.value);
    const end = frames[frames.length - 1].t;
    if (playT >= end) {
      playT = end;
      show(frames.length - 1);
      setPlaying(false);
      return;
    }
    const i = indexAt(playT);
    if (i !== state.index) show(i);
    raf = requestAnimationFrame(tick);
  }

  function setPlaying(on) {
    state.playing = on;
    playBtn.textContent = on ? 'Pause' : 'Play';
    playBtn.setAttribute('aria-pressed', on ? 'true' : 'false');
    cancelAnimationFrame(raf);
    if (on) {
      if (state.index >= frames.length - 1) {
        show(0);
      }
      playT = frames[state.index].t;
      lastTs = 0;
      raf = requestAnimationFrame(tick);
    }
  }

  playBtn.addEventListener('click', () => setPlaying(!state.playing));
  scrub.addEventListener('input', () => {
    show(Number(scrub.value));
    playT = frames[state.index].t;
  });
  gridToggle.addEventListener('change', () => {
    view.showGrid = gridToggle.checked;
    view.draw();
  });
  const onKey = (ev) => {
    if (ev.key === ' ' && !['INPUT', 'SELECT', 'BUTTON', 'TEXTAREA', 'A'].includes(document.activeElement.tagName) && frames.length) {
      ev.preventDefault();
      setPlaying(!state.playing);
    }
  };
  document.addEventListener('keydown', onKey);

  (async () => {
    try {
      const m = await get(`/api/missions/${encodeURIComponent(id)}`);
      const req = m.request || {};
      timeLimit = req.time_limit_s || 600;
      timeline.setLimit(timeLimit);
      title.textContent = `Replay of ${missionName(m, teamLabel)}`;
      // A sweep's mission says so (the name reads "sweep …", not "batch …").
      if (m.batch_id) batchKind(m.batch_id).then((kind) => { if (kind !== 'batch') title.textContent = `Replay of ${missionName(m, teamLabel, kind)}`; }).catch(() => {});
      title.title = `mission ${m.id}`;
      subtitle.replaceChildren(
        `${teamLabel(req.team)} · ${req.scenario || (req.scenario_spec && req.scenario_spec.name) || ''} · detector ${DETECTOR_LABEL[req.detector || 'frame'] || req.detector}`,
        req.detector === 'supervisor' ? [' ', el('span', { class: 'oracle' }, 'ORACLE')] : '',
        ` · seed ${req.seed ?? '?'}`,
      );
      panel.setStatus(m.status);
      const scenario = await scenarioOfMission(m);
      if (closed) return;
      view.setScenario(scenario);
      if (m.result) {
        resultSlot.replaceChildren(resultSummary(m.result));
        reports = (m.result.victims || [])
          .filter((v) => v.reported_position && Number.isFinite(v.detected_at_s))
          .map((v) => ({ t: v.detected_at_s, position: v.reported_position }));
        for (const v of m.result.victims || []) if (Number.isFinite(v.detected_at_s)) panel.noteDetection(v.id, v.detected_at_s);
      }
      if (m.status === 'queued' || m.status === 'running') {
        banner.replaceChildren('This mission has not finished yet: watch it in the ', el('a', { href: `#/live/${id}` }, 'live view'), '.');
        return;
      }
      const r = await get(`/api/missions/${encodeURIComponent(id)}/frames`);
      if (closed) return;
      frames = Array.isArray(r) ? r : r.frames || [];
      if (!frames.length) {
        banner.textContent = req.frame_rate_hz === 0
          ? 'This mission was run with recording off (record none): its result is below; it has no replay.'
          : 'This mission recorded no frames.';
        banner.dataset.noFrames = req.frame_rate_hz === 0 ? 'none' : 'empty';
        return;
      }
      // The recorded events (detections, radio messages, phase changes, arrivals), each
      // shown from the last frame at or before it; a mission without them falls back to
      // what the frames show.
      const recorded = await get(`/api/missions/${encodeURIComponent(id)}/events`).catch(() => null);
      if (closed) return;
      const hasRecorded = recorded && Array.isArray(recorded.events) && recorded.events.length;
      events = hasRecorded
        ? recorded.events.map((e) => ({ index: indexAt(e.t), t: e.t, text: describeEvent(e), kind: e.kind }))
        : deriveEvents(frames);
      logTitle.textContent = hasRecorded ? 'Events (recorded)' : 'Events (derived from the frames)';
      if (hasRecorded) {
        for (const e of recorded.events) {
          if (e.kind === 'phase_changed') panel.notePhase(e.agent, e.phase, e.t);
          if (e.kind === 'victim_detected') panel.noteDetection(e.victim_id, e.t);
        }
        timeline.setEvents(recorded.events.map((e) => ({ ...e, text: describeEvent(e) })));
      }
      timeline.setFrames(frames);
      state.events = events.length;
      state.recordedEvents = recorded ? (recorded.events || []).length : 0;
      robotPts = new Map();
      frames.forEach((f, i) => {
        for (const r of robotsOf(f)) {
          if (!robotPts.has(r.name)) robotPts.set(r.name, new Array(frames.length).fill(null));
          robotPts.get(r.name)[i] = r.pose.position.slice(0, 2);
        }
      });
      let g = -1;
      const firstGrid = frames.find((f) => f.grid);
      if (firstGrid) showGridBar(firstGrid.grid);
      else gridBar.hidden = true;
      gridAt = frames.map((f, i) => {
        if (f.grid) g = i;
        return g;
      });
      grids = new GridHistory(frames);
      state.frames = frames.length;
      scrub.max = String(frames.length - 1);
      scrub.disabled = false;
      playBtn.disabled = false;
      // `#/replay/{id}?t=SECONDS` opens at that time (a link to a moment).
      const at = Number(params && params.get('t'));
      show(Number.isFinite(at) && at > 0 ? indexAt(at) : 0);
    } catch (e) {
      banner.textContent = `Cannot replay mission ${id}: ${e.message}`;
    }
  })();

  return () => {
    closed = true;
    cancelAnimationFrame(raf);
    document.removeEventListener('keydown', onKey);
    view.destroy();
    timeline.destroy();
  };
}
