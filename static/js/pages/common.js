// Pieces shared by the live view and the replay: the side panel, the event log and the
// result summary of a finished mission.

import { el, fmtN, fmtS, DETECTOR_LABEL, COLORS } from '../util.js';
import { teamLabel } from '../teams.js';
import { fleetSummary } from './fleet.js';

/**
 * One line of text for an event of the live stream (or one derived from frames). Events
 * of teams of several robots name their robot (`robot`: `ugv1`, …), shown in capitals as
 * the study's `UAV` and `UGV` are.
 */
export function describeEvent(e, victimName = (id) => id) {
  const pos = (p) => (p ? `(${fmtN(p[0])}, ${fmtN(p[1])})` : '');
  const who = e.robot ? String(e.robot).toUpperCase() : 'UGV';
  const by = e.robot ? ` by ${String(e.robot).toUpperCase()}` : '';
  const uavName = (ev) => String(ev.robot || 'uav').toUpperCase();
  const pct = (soc) => (Number.isFinite(soc) ? `${Math.round(soc * 100)} %` : '?');
  switch (e.kind) {
    case 'victim_detected':
      return `${(e.by || '?').toUpperCase()} detected ${e.victim_id ? victimName(e.victim_id) : 'a victim'} at ${pos(e.position)}`;
    case 'message_sent':
      return `radio sent “${e.text}”${by}`;
    case 'message_received':
      return `radio received “${e.text}”${by}`;
    case 'message_rejected':
      return `radio REJECTED “${e.text}”${by}`;
    case 'victim_reached':
      return `${who} reached ${victimName(e.victim_id)}`;
    case 'victim_passed_undetected':
      return `${who} passed ${victimName(e.victim_id)}, not yet detected (does not count)`;
    case 'target_abandoned':
      return `${who} gave up the target ${pos(e.target)} (${e.reason})`;
    case 'phase_changed':
      return `${(e.agent || '?').toUpperCase()} → ${e.phase}`;
    case 'collision':
      return `${who} collision`;
    case 'battery_low_return':
      return `${uavName(e)} battery low (${pct(e.battery)}): returning to its pad`;
    case 'landed_for_swap':
      return `${uavName(e)} landed for a battery swap (${pct(e.battery)} left)`;
    case 'swap_done':
      return `${uavName(e)} battery swapped (swap ${e.swaps}): taking off`;
    case 'duplicate_visit':
      return `${who} DUPLICATE visit of ${victimName(e.victim_id)} (another UGV was already there)`;
    default:
      return `${e.kind}${e.text ? ` ${e.text}` : ''}${by}`;
  }
}

/** A scrolling event log that sticks to the bottom unless the user scrolled up. */
export class EventLog {
  constructor(limit = 2000) {
    // Not a live region: at 10 Hz it would flood a screen reader; it is focusable so
    // that keyboard users can scroll it.
    this.node = el('div', { class: 'log', role: 'log', 'aria-live': 'off', 'aria-label': 'Event log', tabindex: 0 });
    this.limit = limit;
    this.count = 0;
  }

  add(t, text) {
    const stick = this.node.scrollTop + this.node.clientHeight >= this.node.scrollHeight - 4;
    this.node.append(el('div', { 'data-t': Number.isFinite(t) ? t.toFixed(3) : '' }, el('span', { class: 't' }, `${fmtN(t, 2).padStart(7)} s `), text));
    this.count += 1;
    while (this.node.childElementCount > this.limit) this.node.firstElementChild.remove();
    if (stick) this.node.scrollTop = this.node.scrollHeight;
  }

  clear() {
    this.node.replaceChildren();
    this.count = 0;
  }

  /** Scroll to the first line at or after `t` and mark it (the live timeline's seek). */
  reveal(t) {
    const lines = [...this.node.children];
    const line = lines.find((d) => Number(d.dataset.t) >= t - 1e-3) || lines[lines.length - 1];
    for (const d of this.node.querySelectorAll('.here')) d.classList.remove('here');
    if (!line) return;
    line.classList.add('here');
    this.node.scrollTop = line.offsetTop - this.node.offsetTop - 20;
  }
}

/**
 * The mission's phase at a frame, in the user's words: `search` while the victims are
 * still being looked for (the UAV flies its coverage path, or a SLAM robot scans),
 * `rescue` while ground robots drive to victims found, `search and rescue` when both go
 * on at once, `done` once every victim is reached.
 */
export function phaseOf(frame) {
  const vs = frame.victims || [];
  if (vs.length && vs.every((v) => v.reached)) return 'done';
  const uavs = [frame.uav, ...(frame.other_uavs || [])].filter(Boolean);
  const ugvs = [frame.ugv, ...(frame.other_ugvs || [])].filter(Boolean);
  if (uavs.length) {
    const searching = uavs.some((u) => u.state === 'flying');
    const rescuing = ugvs.some((g) => g.target || g.detour || (g.state !== 'idle' && g.state !== 'init'));
    if (searching && rescuing) return 'search and rescue';
    return searching ? 'search' : 'rescue';
  }
  const rescueStates = ['victim_spotted', 'approach', 'align', 'revisit'];
  if (ugvs.some((g) => rescueStates.includes(g.state))) return 'rescue';
  if (ugvs.length && ugvs.every((g) => g.state === 'done')) return 'done';
  return 'search';
}

/** The side panel: clock, progress (victims reached of all, the phase; the time limit's
 * fraction as a secondary bar), controller states, victims detected and reached. */
export class StatePanel {
  constructor() {
    this.clock = el('div', { class: 'clock', 'aria-label': 'simulated time', id: 'sim-clock' }, '0.0 s');
    this.progress = el('progress', { max: 1, value: 0, id: 'sim-progress', 'aria-label': 'victims reached' });
    this.progressText = el('div', { class: 'small', id: 'sim-progress-text' }, '–');
    this.phase = el('span', { class: 'pill phase', id: 'mission-phase' }, '–');
    this.timeBar = el('progress', { class: 'secondary', max: 1, value: 0, id: 'sim-time-progress', 'aria-label': 'simulated time of the time limit' });
    this.timeText = el('div', { class: 'small muted', id: 'sim-time-text' }, '');
    /** Victim id → simulated time of its first detection (UAV report or SLAM sighting). */
    this.detectedAt = new Map();
    /** Agent → {phase, t}: the latest phase event, which may come after the last frame. */
    this.phases = new Map();
    this.status = el('span', { class: 'pill status-queued', id: 'mission-status' }, 'connecting');
    this.uavState = el('dd', { id: 'uav-state' }, '–');
    this.ugvState = el('dd', { id: 'ugv-state' }, '–');
    this.ugvGoal = el('dd', {}, '–');
    this.victims = el('dd', {}, '–');
    // Robots 1, 2, … of a team of several, a row each (none for the study's teams).
    this.others = el('dl', { class: 'kv', id: 'other-robots', 'aria-label': 'Further robots' });
    this.otherNames = '';
    this.node = el(
      'section',
      { class: 'panel stack', 'aria-label': 'Mission state' },
      el('div', { style: 'display:flex;justify-content:space-between;align-items:center' }, this.clock, this.status),
      el('div', { class: 'progress-row' }, el('span', { class: 'small muted' }, 'Phase '), this.phase),
      this.progress,
      this.progressText,
      this.timeBar,
      this.timeText,
      el(
        'dl',
        { class: 'kv' },
        el('dt', {}, 'UAV'),
        this.uavState,
        el('dt', {}, 'UGV'),
        this.ugvState,
        el('dt', {}, 'UGV goal'),
        this.ugvGoal,
        el('dt', {}, 'Victims'),
        this.victims,
      ),
      this.others,
    );
  }

  /** One line with the outcome once the mission has ended (details in the summary). */
  showOutcome(r) {
    const line = el(
      'div',
      { class: 'outcome-line', id: 'outcome-line' },
      'Ended: ',
      el('span', { class: `outcome outcome-${r.outcome}` }, r.outcome),
      Number.isFinite(r.mission_time_s) ? ` — all victims reached at ${fmtS(r.mission_time_s)}` : ` at ${fmtS(r.sim_time_s)}`,
      ' ',
      el('a', { href: '#result-summary', onclick: (ev) => { ev.preventDefault(); document.getElementById('result-summary').scrollIntoView(); } }, 'details'),
    );
    const old = this.node.querySelector('#outcome-line');
    if (old) old.replaceWith(line);
    else this.node.append(line);
  }

  setStatus(status) {
    this.status.textContent = status;
    this.status.className = `pill status-${status}`;
  }

  /** A victim detected at `t` (from a `victim_detected` event or the result). */
  noteDetection(victimId, t) {
    if (victimId && !(this.detectedAt.get(victimId) <= t)) this.detectedAt.set(victimId, t);
  }

  /** A controller's phase event (it may come after the last frame of the recording). */
  notePhase(agent, phase, t) {
    this.phases.set(agent, { phase, t });
  }

  /** A robot's state at `frame`: the frame's, unless a later phase event says otherwise. */
  stateOf(agent, robot, t) {
    const p = this.phases.get(agent);
    return p && p.t > t + 1e-9 && this.atEnd ? p.phase : robot.state;
  }

  update(frame, timeLimit) {
    this.clock.textContent = fmtS(frame.t);
    const vs0 = frame.victims || [];
    const reached = vs0.filter((v) => v.reached).length;
    this.progress.max = Math.max(1, vs0.length);
    this.progress.value = reached;
    this.progress.dataset.reached = String(reached);
    this.progress.dataset.total = String(vs0.length);
    this.progressText.textContent = `${reached} of ${vs0.length} victims reached`;
    const phase = phaseOf(frame);
    this.phase.textContent = phase;
    this.phase.dataset.phase = phase;
    if (timeLimit > 0) {
      this.timeBar.value = Math.min(1, frame.t / timeLimit);
      this.timeText.textContent = `${fmtN(frame.t, 1)} s of the ${fmtN(timeLimit, 0)} s time limit`;
    }
    const u = frame.uav;
    const uState = u ? this.stateOf('uav', u, frame.t) : null;
    this.uavState.textContent = u
      ? `${uState}${uState === 'flying' ? `, waypoint ${u.waypoint}` : ''}, alt ${fmtN(u.position[2])} m`
      : 'none (ground robots alone)';
    const g = frame.ugv;
    this.ugvState.textContent = g ? `${this.stateOf('ugv', g, frame.t)} at (${fmtN(g.position[0])}, ${fmtN(g.position[1])})` : '–';
    const p = (q) => `(${fmtN(q[0])}, ${fmtN(q[1])})`;
    this.ugvGoal.textContent = g && (g.detour || g.target)
      ? [g.target ? `target ${p(g.target)}` : null, g.detour ? `detour ${p(g.detour)}` : null].filter(Boolean).join(', ')
      : 'none';
    const vs = frame.victims || [];
    // Detected: reported by a UAV (tagged) or sighted by a SLAM robot, by this time.
    const detected = vs.filter((v) => v.tagged || v.reached || this.detectedAt.get(v.id) <= frame.t + 1e-9).length;
    this.victims.textContent = `${detected}/${vs.length} detected, ${vs.filter((v) => v.reached).length}/${vs.length} reached`;
    this.updateOthers(frame, p);
  }

  /** The rows of robots 1, 2, …: rebuilt when the team's robots change, else updated. */
  updateOthers(frame, p) {
    const rows = [
      ...(frame.other_uavs || []).map((u, i) => [`UAV uav${i + 1}`, `${u.state}, waypoint ${u.waypoint}, alt ${fmtN(u.position[2])} m`]),
      ...(frame.other_ugvs || []).map((g, i) => [`UGV ugv${i + 1}`, `${g.state} at ${p(g.position)}${g.target ? `, target ${p(g.target)}` : ''}`]),
    ];
    const names = rows.map(([name]) => name).join('|');
    if (names !== this.otherNames) {
      this.otherNames = names;
      this.others.replaceChildren(...rows.flatMap(([name]) => [el('dt', {}, name), el('dd', {}, '')]));
    }
    const dds = this.others.querySelectorAll('dd');
    rows.forEach(([, text], i) => { dds[i].textContent = text; });
  }
}

/** Legend of the arena symbols. */
export function legend() {
  const item = (color, text) => el('span', {}, el('i', { style: `background:${color}` }), text);
  return el(
    'div',
    { class: 'legend', 'aria-label': 'Legend' },
    item(COLORS.uav, 'UAV, path, camera footprint'),
    item(COLORS.ugv, 'UGV, path'),
    item(COLORS.target, 'UGV target / radio'),
    item(COLORS.detour, 'detour / occupied cell'),
    item(COLORS.victim, 'victim'),
    item(COLORS.tagged, 'victim reported by a UAV (× = reported position), ✓ reached'),
  );
}

/** Link to a finished mission's MCAP recording (GET /api/missions/{id}/recording.mcap),
 *  for Foxglove or Lichtblick; see docs/recordings.md. */
export function mcapLink(id) {
  return el('a', { class: 'btn mcap-link', href: `/api/missions/${encodeURIComponent(id)}/recording.mcap`, download: `mission-${id}.mcap`, title: 'MCAP recording: open it in Foxglove or Lichtblick' }, 'Download MCAP (Foxglove)');
}

/**
 * The rescue time in words: the result's, or why there is none (sim-core: a run that
 * reached every victim before its search ended has no rescue phase).
 */
function rescueTime(r) {
  if (Number.isFinite(r.rescue_time_s)) return fmtS(r.rescue_time_s);
  if (r.outcome === 'success') return 'none: every victim was reached before the search ended';
  return 'not reached: the mission did not reach every victim';
}

/** Summary of a `MissionResult`. */
export function resultSummary(r) {
  // Teams of several robots say which UGV reached a victim and how many arrived there.
  const byRobot = (r.victims || []).some((v) => v.reached_by || v.visits);
  const heads = ['victim', 'detected by', 'detected', 'report error', 'reached', ...(byRobot ? ['reached by', 'visits'] : [])];
  const victims = el(
    'table',
    {},
    el('thead', {}, el('tr', {}, heads.map((h, i) => el('th', { class: i > 1 && h !== 'reached by' ? 'num' : null, scope: 'col' }, h)))),
    el(
      'tbody',
      {},
      (r.victims || []).map((v) =>
        el(
          'tr',
          {},
          el('td', {}, v.id),
          el('td', {}, v.detected_by || '–'),
          el('td', { class: 'num' }, fmtS(v.detected_at_s)),
          el('td', { class: 'num' }, Number.isFinite(v.report_error_m) ? `${fmtN(v.report_error_m, 3)} m` : '–'),
          el('td', { class: 'num' }, fmtS(v.reached_at_s)),
          byRobot ? [el('td', {}, v.reached_by || '–'), el('td', { class: 'num' }, String(v.visits ?? 0))] : null,
        ),
      ),
    ),
  );
  const radio = r.radio || {};
  const oracle = r.detector === 'supervisor';
  return el(
    'section',
    { class: 'panel result', id: 'result-summary', 'aria-labelledby': 'result-title', 'data-outcome': r.outcome },
    el('h2', { id: 'result-title' }, 'Result: ', el('span', { class: `outcome outcome-${r.outcome}` }, r.outcome)),
    el(
      'dl',
      { class: 'kv' },
      el('dt', {}, 'mission time'),
      el('dd', { id: 'result-mission-time' }, fmtS(r.mission_time_s)),
      el('dt', {}, 'search time'),
      el('dd', {}, fmtS(r.search_time_s)),
      el('dt', { title: 'From the end of the search to the last victim reached' }, 'rescue time'),
      el('dd', {}, rescueTime(r)),
      el('dt', { title: "The study's own end point: when the UGV's controller believed it was done" }, 'controller done'),
      el('dd', { id: 'result-controller-done' }, fmtS(r.controller_done_s)),
      el('dt', {}, 'simulated'),
      el('dd', {}, `${fmtS(r.sim_time_s)} in ${r.steps ?? '–'} steps`),
      el('dt', {}, 'wall clock'),
      el('dd', {}, `${fmtS(r.wall_time_s, 2)} (${fmtN(r.real_time_factor, 1)}× real time)`),
      el('dt', {}, 'team'),
      el('dd', { id: 'result-team', 'data-team': r.team }, teamLabel(r.team)),
      el('dt', {}, 'detector'),
      el('dd', {}, DETECTOR_LABEL[r.detector] || r.detector, oracle ? [' ', el('span', { class: 'oracle' }, 'ORACLE')] : null),
      el('dt', {}, 'seed'),
      el('dd', {}, String(r.seed)),
      el('dt', {}, 'paths'),
      el('dd', {}, `UAV ${fmtN(r.uav_path_m)} m, UGV ${fmtN(r.ugv_path_m)} m`),
      el('dt', {}, 'UGV collisions'),
      el('dd', {}, String(r.ugv_collisions ?? '–')),
      el('dt', {}, 'radio'),
      el('dd', {}, `${radio.sent ?? 0} sent, ${radio.received ?? 0} received, ${radio.rejected ?? 0} rejected, ${radio.dropped ?? 0} lost`),
      el('dt', {}, 'version'),
      el('dd', {}, r.version || '–'),
    ),
    el('h3', {}, 'Victims'),
    el('div', { class: 'table-wrap' }, victims),
    fleetSummary(r.fleet),
  );
}

/** Events implied by consecutive frames: [{index, t, text}]. */
export function deriveEvents(frames) {
  const out = [];
  let prev = null;
  frames.forEach((f, index) => {
    const pv = new Map(prev ? prev.victims.map((v) => [v.id, v]) : []);
    for (const v of f.victims || []) {
      const p = pv.get(v.id);
      if (v.tagged && !(p && p.tagged)) out.push({ index, t: f.t, text: `${v.id} tagged (reported by the UAV)` });
      if (v.reached && !(p && p.reached)) out.push({ index, t: f.t, text: `UGV reached ${v.id}` });
    }
    if (f.uav && (!prev || !prev.uav || prev.uav.state !== f.uav.state)) out.push({ index, t: f.t, text: `UAV → ${f.uav.state}` });
    if (f.ugv && (!prev || prev.ugv.state !== f.ugv.state)) out.push({ index, t: f.t, text: `UGV → ${f.ugv.state}` });
    // Robots 1, 2, … of a team of several, by name.
    for (const kind of ['uav', 'ugv']) {
      const now = f[`other_${kind}s`] || [];
      const before = (prev && prev[`other_${kind}s`]) || [];
      now.forEach((r, i) => {
        if (!before[i] || before[i].state !== r.state) out.push({ index, t: f.t, text: `${kind.toUpperCase()}${i + 1} → ${r.state}` });
      });
    }
    prev = f;
  });
  return out;
}
