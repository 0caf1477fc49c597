// What each robot of a team did and what the team did as a team, from a result's
// `fleet` (absent in results stored before teams of several robots): a table with a row
// per robot (path, collisions, victims, busy and idle time, a UAV's battery swaps) and the team's figures
// (robot-seconds, duplicate visits, contacts between ground robots, and the counters of
// the ground robots' own radio messages: claims, DONE, FREE, SEEN).

import { el, fmtN, fmtS } from '../util.js';
import { parseRobot, robotColor } from '../robots.js';

const COLUMNS = [
  ['robot', null],
  ['path', 'num'],
  ['collisions', 'num'],
  ['victims', 'num'],
  ['busy', 'num'],
  ['idle', 'num'],
  ['battery swaps', 'num'],
];

/** A UAV's batteries: swaps, time on the pad, lowest charge (`–`: a UGV, or unlimited). */
function batteryText(b) {
  if (!b) return '–';
  return `${b.swaps} (pad ${fmtS(b.pad_s)}, lowest ${Math.round(b.min_soc * 100)} %)`;
}

function robotCell(name) {
  const r = parseRobot(name);
  return el('td', {}, r ? el('span', { class: 'team-dot', style: `background:${robotColor(r.kind, r.index)}` }) : null, name);
}

/** The fleet section of a result summary, or null when the result has no `fleet`. */
export function fleetSummary(fleet) {
  if (!fleet || !Array.isArray(fleet.robots)) return null;
  const count = (v) => (Number.isFinite(v) ? String(v) : '–');
  const rows = fleet.robots.map((r) =>
    el(
      'tr',
      { 'data-robot': r.robot },
      robotCell(r.robot),
      el('td', { class: 'num' }, Number.isFinite(r.path_m) ? `${fmtN(r.path_m)} m` : '–'),
      el('td', { class: 'num' }, count(r.collisions)),
      el('td', { class: 'num' }, count(r.victims)),
      el('td', { class: 'num' }, fmtS(r.busy_s)),
      el('td', { class: 'num' }, fmtS(r.idle_s)),
      el('td', { class: 'num', 'data-swaps': r.battery ? r.battery.swaps : '' }, batteryText(r.battery)),
    ),
  );
  const peer = fleet.peer_radio || {};
  return el(
    'div',
    { id: 'fleet-summary' },
    el('h3', {}, 'Robots'),
    el(
      'div',
      { class: 'table-wrap' },
      el(
        'table',
        { id: 'fleet-table' },
        el('thead', {}, el('tr', {}, COLUMNS.map(([h, cls]) => el('th', { class: cls, scope: 'col' }, h)))),
        el('tbody', {}, rows),
      ),
    ),
    el(
      'dl',
      { class: 'kv', style: 'margin-top:8px' },
      el('dt', { title: 'Robots × the time the mission took (to full rescue, or until it stopped)' }, 'robot-seconds'),
      el('dd', { id: 'fleet-robot-seconds' }, fmtS(fleet.robot_seconds)),
      el('dt', { title: 'Arrivals of a UGV at a victim another UGV had already reached' }, 'duplicate visits'),
      el('dd', { id: 'fleet-duplicates' }, count(fleet.duplicate_visits)),
      el('dt', { title: 'Collision starts between two UGVs' }, 'robot contacts'),
      el('dd', {}, count(fleet.robot_contacts)),
      el('dt', { title: "The ground robots' own messages to each other, a copy per receiver" }, 'UGV peer radio'),
      el('dd', {}, `${peer.sent ?? 0} sent, ${peer.received ?? 0} received, ${peer.rejected ?? 0} rejected, ${peer.dropped ?? 0} lost`),
    ),
  );
}
