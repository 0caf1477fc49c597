// The robots of a recorded frame and how the arena view tells them apart: UAV 0 (`uav`)
// and `other_uavs` (`uav1`, `uav2`, …), UGV 0 (`ugv`) and `other_ugvs` (`ugv1`, …), each
// with its robot name (as in `result.fleet.robots` and in events) and its colour. Robot 0
// of each kind keeps the colour it always had, so a one-robot team looks as it did.
//
// `RobotKey` lists the robots drawn, one element per robot carrying `data-robot` (its
// name) and `data-kind`: a visible key for teams of several robots, a screen-reader-only
// list for the study's teams (whose arena looks as before).

import { el, fmtN, COLORS } from './util.js';

// Lighter and darker shades of each kind's hue: kind by hue, robot by shade and label.
const UAV_COLORS = [COLORS.uav, '#B5E2FA', '#2A88C8', '#7FD0D8'];
const UGV_COLORS = [COLORS.ugv, '#FFD36B', '#C06A00', '#F2B8A0'];

/** Robot `i` of a kind (`uav` or `ugv`): `uav`, `uav1`, `uav2`, … */
export function robotName(kind, i) {
  return i === 0 ? kind : `${kind}${i}`;
}

/** The arena colour of robot `i` of a kind. */
export function robotColor(kind, i) {
  const list = kind === 'uav' ? UAV_COLORS : UGV_COLORS;
  return list[i % list.length];
}

/** `{kind, index}` of a robot name (`uav`, `ugv2`, …), or null. */
export function parseRobot(name) {
  const m = /^(uav|ugv)(\d*)$/.exec(String(name ?? ''));
  return m ? { kind: m[1], index: m[2] ? Number(m[2]) : 0 } : null;
}

/**
 * The robots of a frame, UAVs first then UGVs (the order of `result.fleet.robots`):
 * `[{name, kind, index, color, pose}]`, `pose` being the frame's UavFrame or UgvFrame.
 */
export function robotsOf(frame) {
  const out = [];
  const add = (kind, poses) =>
    poses.forEach((pose, index) => {
      if (pose) out.push({ name: robotName(kind, index), kind, index, color: robotColor(kind, index), pose });
    });
  if (frame.uav) add('uav', [frame.uav, ...(frame.other_uavs || [])]);
  if (frame.ugv) add('ugv', [frame.ugv, ...(frame.other_ugvs || [])]);
  return out;
}

/** Whether a frame shows a team of several robots of one kind. */
export function isFleetFrame(frame) {
  return !!frame && ((frame.other_uavs || []).length > 0 || (frame.other_ugvs || []).length > 0);
}

/** `rgba(…)` of a `#rrggbb` colour at opacity `a`. */
export function withAlpha(hex, a) {
  const n = parseInt(hex.slice(1), 16);
  return `rgba(${(n >> 16) & 255},${(n >> 8) & 255},${n & 255},${a})`;
}

/** One line about a robot's pose for the key (state and position). */
function poseText(r) {
  const p = r.pose.position;
  const alt = r.kind === 'uav' ? `, alt ${fmtN(p[2])} m` : '';
  const battery = Number.isFinite(r.pose.battery) ? `, battery ${Math.round(r.pose.battery * 100)} %` : '';
  return `${r.pose.state} at (${fmtN(p[0])}, ${fmtN(p[1])})${alt}${battery}`;
}

/** The list of robots drawn in an arena view, kept in step with each frame drawn. */
export class RobotKey {
  constructor() {
    this.node = el('ul', { class: 'robot-key', 'aria-label': 'Robots in the arena', id: 'robot-key' });
    this.names = '';
    this.items = [];
  }

  /** Show `robots` (from `robotsOf`); `visible`: a team of several robots. */
  update(robots, visible) {
    const names = robots.map((r) => r.name).join(' ');
    if (names !== this.names) {
      this.names = names;
      this.items = robots.map((r) => {
        const state = el('span', { class: 'small muted' });
        const li = el('li', { 'data-robot': r.name, 'data-kind': r.kind }, el('i', { style: `background:${r.color}` }), el('b', {}, r.name), ' ', state);
        return { li, state };
      });
      this.node.replaceChildren(...this.items.map((i) => i.li));
    }
    robots.forEach((r, i) => {
      this.items[i].state.textContent = poseText(r);
    });
    this.node.classList.toggle('visually-hidden', !visible);
  }

  clear() {
    this.names = '';
    this.items = [];
    this.node.replaceChildren();
  }
}
