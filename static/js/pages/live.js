// Live view of one mission: follows GET /api/missions/{id}/live (WebSocket).
// Messages: first `snapshot` {scenario, state}, then `frame` / `event`, last `result`.
// Joining a finished mission gives snapshot + result; the page then loads the recorded
// frames once so the paths of the whole run are drawn. Under the arena a timeline of the
// events so far (markers; a click scrolls the log to that moment) and small time-series
// plots.
//
// For tests: `window.sarLive` = {id, frames, events, lastFrame, result, uavPositions}
// (uavPositions: the distinct UAV positions drawn so far, at most 50); the robots drawn
// are the `[data-robot]` items of `#robot-key`.

import { el, fmtN, missionName, shortId, DETECTOR_LABEL } from '../util.js';
import { Timeline } from '../timeline.js';
import { batchKind, get, post, liveUrl, scenarioOfMission } from '../api.js';
import { ArenaView, applyGrid, overlayLabel } from '../arena.js';
import { RobotKey } from '../robots.js';
import { teamLabel } from '../teams.js';
import { EventLog, StatePanel, deriveEvents, describeEvent, legend, mcapLink, resultSummary } from './common.js';

const MAX_RECONNECTS = 5;

/** Mount the page for mission `arg`. */
export function mount(root, { arg: id }) {
  if (!id) {
    root.append(el('p', { class: 'empty' }, 'No mission selected. Pick one on the ', el('a', { href: '#/missions' }, 'Missions'), ' page.'));
    return () => {};
  }
  const title = el('h1', {}, `Mission ${shortId(id)}`);
  const subtitle = el('div', { class: 'muted small' }, '');
  const cancelBtn = el('button', { type: 'button', hidden: true }, 'Cancel mission');
  const replayLink = el('a', { class: 'btn', href: `#/replay/${id}`, hidden: true }, 'Replay');
  const gridToggle = el('input', { type: 'checkbox', id: 'grid-toggle', checked: true });
  // Shown once a frame carries an occupancy grid (slam_ugv and explorer missions).
  const gridLabel = el('span', { id: 'grid-label' }, overlayLabel(null));
  const gridBar = el('div', { class: 'toolbar', hidden: true }, el('label', { for: 'grid-toggle', style: 'display:flex;gap:6px;align-items:center' }, gridToggle, gridLabel));
  const showGridBar = (grid) => {
    gridBar.hidden = false;
    gridLabel.textContent = overlayLabel(grid);
  };
  const canvas = el('canvas', { class: 'arena', id: 'live-canvas', role: 'img', 'aria-label': 'Top-down live view of the arena' });
  const banner = el('div', { class: 'form-error', role: 'status', id: 'live-banner' });
  const panel = new StatePanel();
  const log = new EventLog();
  const resultSlot = el('div', { id: 'result-slot' });
  const robotKey = new RobotKey();
  const zoomSlot = el('div');
  // Live, a marker cannot rewind a running mission: it shows that moment in the event
  // log; once the mission has ended it opens the replay at that time.
  const timeline = new Timeline({
    onSeek: (t) => {
      if (state.result && state.result.outcome) location.hash = `#/replay/${id}?t=${t.toFixed(2)}`;
      else log.reveal(t);
    },
  });

  root.append(
    el('div', { class: 'toolbar' }, el('div', { style: 'flex:1' }, title, subtitle), replayLink, cancelBtn),
    banner,
    el(
      'div',
      { class: 'live' },
      el(
        'section',
        { class: 'panel', 'aria-label': 'Arena' },
        gridBar,
        el('div', { class: 'canvas-wrap' }, canvas),
        zoomSlot,
        robotKey.node,
        legend(),
        timeline.node,
      ),
      el('div', { class: 'stack' }, panel.node, el('section', { class: 'panel', 'aria-label': 'Events' }, el('h2', {}, 'Event log'), log.node)),
    ),
    resultSlot,
  );

  const view = new ArenaView(canvas, { robotKey, maxHeightPx: window.innerHeight * 0.55 });
  zoomSlot.append(view.zoomControls());
  const state = { id, frames: 0, events: 0, lastFrame: null, result: null, uavPositions: [] };
  window.sarLive = state;
  let mission = null;
  let timeLimit = 600;
  let ws = null;
  let closed = false;
  let reconnects = 0;
  let noStream = false;
  let scenarioReady = false;
  const pending = [];
  let victimNames = (v) => v;

  gridToggle.addEventListener('change', () => {
    view.showGrid = gridToggle.checked;
    view.draw();
  });

  cancelBtn.addEventListener('click', async () => {
    cancelBtn.disabled = true;
    try {
      await post(`/api/missions/${encodeURIComponent(id)}/cancel`);
    } catch (e) {
      banner.textContent = e.status === 401 ? 'Cancelling needs the API token: enter it on the Launch page.' : e.message;
    } finally {
      cancelBtn.disabled = false;
    }
  });

  get(`/api/missions/${encodeURIComponent(id)}`)
    .then((m) => {
      if (closed) return;
      mission = m;
      const req = m.request || {};
      timeLimit = req.time_limit_s || 600;
      timeline.setLimit(timeLimit);
      title.textContent = `Mission ${missionName(m, teamLabel)}`;
      // A sweep's mission says so (the name reads "sweep …", not "batch …").
      if (m.batch_id) batchKind(m.batch_id).then((kind) => { if (kind !== 'batch') title.textContent = `Mission ${missionName(m, teamLabel, kind)}`; }).catch(() => {});
      title.title = `mission ${m.id}`;
      const scen = req.scenario || (req.scenario_spec && req.scenario_spec.name) || '';
      subtitle.replaceChildren(
        `${teamLabel(req.team)} · ${scen} · detector ${DETECTOR_LABEL[req.detector || 'frame'] || req.detector}`,
        req.detector === 'supervisor' ? [' ', el('span', { class: 'oracle' }, 'ORACLE')] : '',
        ` · seed ${req.seed ?? m.seed ?? '?'} · pace ${req.pace ? `${req.pace}×` : 'as fast as possible'}`,
      );
      panel.setStatus(m.status);
      cancelBtn.hidden = !(m.status === 'queued' || m.status === 'running');
      if (!scenarioReady) {
        scenarioOfMission(m)
          .then((s) => {
            if (!scenarioReady && !closed) setScenario(s);
          })
          .catch(() => {});
      }
    })
    .catch((e) => {
      banner.textContent = `Mission ${id}: ${e.message}`;
      // An unknown mission has no stream: do not open one (it would only fail).
      if (e.status === 404 || e.status === 400) noStream = true;
    })
    .finally(() => {
      if (!closed && !noStream) connect();
    });

  function setScenario(s) {
    view.setScenario(s);
    scenarioReady = true;
    const names = new Map((s.victims || []).map((v) => [v.id, v.id]));
    victimNames = (v) => names.get(v) || v;
    for (const m of pending.splice(0)) handle(m);
  }

  function onFrame(f) {
    if (f.grid) showGridBar(f.grid);
    view.setFrame(f);
    panel.update(f, timeLimit);
    timeline.addFrame(f);
    timeline.setCursor(f.t);
    state.frames += 1;
    state.lastFrame = f;
    if (f.uav) {
      const p = [Number(canvas.dataset.uavX), Number(canvas.dataset.uavY)];
      const last = state.uavPositions[state.uavPositions.length - 1];
      if ((!last || last[0] !== p[0] || last[1] !== p[1]) && state.uavPositions.length < 50) state.uavPositions.push(p);
    }
  }

  function onEvent(e, animate = true) {
    state.events += 1;
    log.add(e.t, describeEvent(e, victimNames));
    if (e.kind === 'phase_changed') panel.notePhase(e.agent, e.phase, e.t);
    if (e.kind === 'victim_detected') panel.noteDetection(e.victim_id, e.t);
    timeline.addEvent({ ...e, text: describeEvent(e, victimNames) });
    if (e.kind === 'message_sent' && animate) view.radio(e.text, e.robot);
    if (e.kind === 'victim_detected' && e.position) {
      view.addReport(e.position);
      view.draw();
    }
  }

  async function onResult(r, status) {
    state.result = r;
    panel.setStatus(status || (r.outcome === 'cancelled' ? 'cancelled' : 'finished'));
    cancelBtn.hidden = true;
    replayLink.hidden = false;
    resultSlot.replaceChildren(resultSummary(r), el('p', {}, mcapLink(id)));
    panel.showOutcome(r);
    const finish = () => {
      // The result is the authority on the end state: the last recorded frame may
      // precede the step in which the last victim was reached.
      const f = state.lastFrame;
      if (f && Array.isArray(r.victims)) {
        const byId = new Map(r.victims.map((v) => [v.id, v]));
        const victims = f.victims.map((v) => {
          const rv = byId.get(v.id);
          return rv ? { ...v, tagged: v.tagged || rv.detected_by === 'uav', reached: v.reached || Number.isFinite(rv.reached_at_s) } : v;
        });
        const last = { ...f, victims };
        view.setFrame(last, false);
        panel.atEnd = true;
        for (const v of r.victims) if (Number.isFinite(v.detected_at_s)) panel.noteDetection(v.id, v.detected_at_s);
        panel.update(last, timeLimit);
        state.lastFrame = last;
      }
      panel.clock.textContent = `${fmtN(r.sim_time_s, 1)} s`;
    };
    finish();
    if (state.frames < 2) {
      // Joined after the end: draw the whole run from the recorded frames.
      try {
        const frames = await get(`/api/missions/${encodeURIComponent(id)}/frames`);
        const list = Array.isArray(frames) ? frames : frames.frames || [];
        if (closed) return;
        for (const f of list) {
          view.appendPaths(f);
          if (f.grid) {
            view.grid = applyGrid(view.grid, f.grid);
            showGridBar(f.grid);
          }
        }
        // The recorded events for the timeline and the log (the stream had none for us).
        const recorded = await get(`/api/missions/${encodeURIComponent(id)}/events`).catch(() => null);
        if (closed) return;
        const evs = (recorded && recorded.events) || [];
        if (log.count === 0 && evs.length) for (const e of evs) onEvent(e, false);
        timeline.setFrames(list);
        if (list.length) onFrame(list[list.length - 1]);
        if (log.count === 0) for (const e of deriveEvents(list)) log.add(e.t, e.text);
        finish();
      } catch {
        // Frames are optional for the summary; the banner stays quiet.
      }
    }
    get(`/api/missions/${encodeURIComponent(id)}`)
      .then((m) => {
        if (!closed) panel.setStatus(m.status);
      })
      .catch(() => {});
  }

  function handle(msg) {
    if (!scenarioReady && msg.type !== 'snapshot') {
      pending.push(msg);
      return;
    }
    switch (msg.type) {
      case 'snapshot': {
        if (msg.scenario && !scenarioReady) setScenario(msg.scenario);
        const status = (msg.mission && msg.mission.status) || msg.status;
        if (status) panel.setStatus(status);
        for (const e of msg.events || []) onEvent(e, false);
        const f = msg.frame || msg.state;
        if (f) onFrame(f);
        if (f && f.t > 0.5 && status === 'running') {
          log.add(f.t, 'joined here: paths are drawn from now on (the replay has the whole run)');
        }
        break;
      }
      case 'frame':
        panel.setStatus('running');
        onFrame(msg);
        break;
      case 'event':
        onEvent(msg);
        break;
      case 'result':
        if (msg.result) {
          onResult(msg.result, msg.status);
        } else {
          // No result: the mission failed (or was cancelled before it ran).
          state.result = { outcome: msg.status || 'failed' };
          panel.setStatus(msg.status || 'failed');
          cancelBtn.hidden = true;
          const err = msg.error && (msg.error.message || msg.error);
          banner.textContent = `Mission ${msg.status || 'failed'}${err ? `: ${err}` : ''}.`;
        }
        break;
      case 'error':
        banner.textContent = msg.message || 'The live stream reported an error.';
        break;
      default:
        break;
    }
  }

  function connect() {
    ws = new WebSocket(liveUrl(id));
    ws.addEventListener('message', (ev) => {
      let msg;
      try {
        msg = JSON.parse(ev.data);
      } catch {
        return;
      }
      handle(msg);
    });
    ws.addEventListener('open', () => {
      banner.textContent = '';
    });
    ws.addEventListener('close', () => {
      if (closed || state.result) return;
      if (reconnects < MAX_RECONNECTS) {
        reconnects += 1;
        banner.textContent = `Live stream closed; reconnecting (${reconnects}/${MAX_RECONNECTS})…`;
        setTimeout(() => {
          if (!closed) {
            // The new snapshot carries the state and the events so far: start afresh.
            view.clearMission();
            log.clear();
            state.uavPositions = [];
            connect();
          }
        }, 1000 * reconnects);
      } else {
        banner.textContent = 'Live stream closed. The mission may have failed; see the Missions page.';
        if (mission) panel.setStatus(mission.status);
      }
    });
  }
  return () => {
    closed = true;
    if (ws) ws.close();
    view.destroy();
    timeline.destroy();
  };
}
