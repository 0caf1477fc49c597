// Team compositions and their names as the API spells them (sim-core's `Team`): the
// study's two teams keep theirs, `uav_ugv` (1 UAV + 1 UGV) and `slam_ugv` (1 SLAM UGV
// alone); any other team of k UAVs (0–4) and m UGVs (1–4) is `{k}uav_{m}ugv` when drones
// guide the ground robots, `slam_{m}ugv` when SLAM ground robots work alone,
// `explorer_ugv` / `explorer_{m}ugv` when exploring ground robots do, and
// `uav_explorer_ugv` / `{k}uav_explorer_{m}ugv` when exploring ground robots have drones
// reporting to them.
// A name the page does not know is shown as it is: names are just strings.

import { COLORS, TEAM_LABEL } from './util.js';

/** Most UAVs and UGVs a team can have (sim-core's `MAX_UAVS`, `MAX_UGVS`). */
export const MAX_UAVS = 4;
export const MAX_UGVS = 4;

/** Compositions offered as checkboxes for batches: [uavs, ugvs]. */
export const COMMON_COMPOSITIONS = [
  [0, 1],
  [0, 2],
  [1, 1],
  [2, 1],
  [1, 2],
  [2, 2],
];

/** What a ground-only team's robots run: the study's SLAM robot or the explorer. */
export const GROUND_CONTROLLERS = { slam: 'SLAM (the study’s ground robot)', explorer: 'explorer (frontier exploration, the strongest ground robot)' };

/** What the ground robots of a team with drones run: the study's or the explorer. */
export const DRONE_CONTROLLERS = { drone_guided: 'drone-guided (the study’s: drives to each report)', explorer: 'explorer (drives to the reports, explores on its own meanwhile)' };

/**
 * The controllers offered for a team with `uavs` drones, and which of them `controller`
 * stands for there (`explorer` stays itself; any other is the kind's own).
 * @returns {{choices: Object<string, string>, value: string}}
 */
export function controllersFor(uavs, controller) {
  const choices = uavs > 0 ? DRONE_CONTROLLERS : GROUND_CONTROLLERS;
  return { choices, value: controller === 'explorer' ? 'explorer' : Object.keys(choices)[0] };
}

/**
 * The API name of a team of `uavs` UAVs and `ugvs` UGVs whose ground robots run
 * `controller`: `explorer` with drones or without; any other is the drone-guided robot
 * with drones and the SLAM robot without.
 */
export function teamName(uavs, ugvs, controller = 'slam') {
  if (uavs === 0) {
    const kind = controller === 'explorer' ? 'explorer' : 'slam';
    return ugvs === 1 ? `${kind}_ugv` : `${kind}_${ugvs}ugv`;
  }
  if (controller === 'explorer') return uavs === 1 && ugvs === 1 ? 'uav_explorer_ugv' : `${uavs}uav_explorer_${ugvs}ugv`;
  return uavs === 1 && ugvs === 1 ? 'uav_ugv' : `${uavs}uav_${ugvs}ugv`;
}

/**
 * `{uavs, ugvs}` of a team given by name (or as the API's object form), or null for a
 * name that is not a composition.
 */
export function parseTeam(team) {
  if (team && typeof team === 'object') {
    const uavs = Number(team.uavs ?? 0);
    const ugvs = Number(team.ugvs ?? 1);
    const controller = team.ugv_controller === 'explorer' ? 'explorer' : uavs > 0 ? 'drone_guided' : 'slam';
    return Number.isInteger(uavs) && Number.isInteger(ugvs) ? { uavs, ugvs, controller } : null;
  }
  const s = String(team ?? '');
  if (s === 'uav_ugv') return { uavs: 1, ugvs: 1, controller: 'drone_guided' };
  if (s === 'uav_explorer_ugv') return { uavs: 1, ugvs: 1, controller: 'explorer' };
  let m = /^(slam|explorer)_([1-9]?)ugv$/.exec(s);
  if (m) return { uavs: 0, ugvs: m[2] ? Number(m[2]) : 1, controller: m[1] };
  m = /^([1-9])uav_([1-9])ugv$/.exec(s);
  if (m) return { uavs: Number(m[1]), ugvs: Number(m[2]), controller: 'drone_guided' };
  m = /^([1-9])uav_explorer_([1-9])ugv$/.exec(s);
  if (m) return { uavs: Number(m[1]), ugvs: Number(m[2]), controller: 'explorer' };
  return null;
}

/** The name of a team given either way (name or `{uavs, ugvs}`). */
export function teamKey(team) {
  if (team && typeof team === 'object') {
    const c = parseTeam(team);
    return c ? teamName(c.uavs, c.ugvs, c.controller) : String(team);
  }
  return String(team ?? '');
}

/** Whether the team has drones (either drone kind; false for the ground-only teams). */
export function isDroneTeam(team) {
  const c = parseTeam(team);
  return c ? c.uavs > 0 : false;
}

/** Whether the team's robots are explorers alone (ground robots, exploring, no drones). */
export function isExplorerTeam(team) {
  const c = parseTeam(team);
  return !!c && c.controller === 'explorer' && c.uavs === 0;
}

/** Human name of a team: the study's two by their labels, others by their counts. */
export function teamLabel(team) {
  const name = teamKey(team);
  if (TEAM_LABEL[name]) return TEAM_LABEL[name];
  const c = parseTeam(name);
  if (!c) return name || '–';
  const n = (k, one) => `${k} ${one}${k === 1 ? '' : 's'}`;
  if (c.uavs === 0) return n(c.ugvs, c.controller === 'explorer' ? 'Explorer UGV' : 'SLAM UGV');
  return `${n(c.uavs, 'UAV')} + ${n(c.ugvs, c.controller === 'explorer' ? 'Explorer UGV' : 'UGV')}`;
}

// Other compositions: drone-guided teams in blues and greens, SLAM teams in reds, so a
// team's kind reads from its colour (the study's two keep theirs).
const DRONE_COLORS = ['#56B4E9', '#009E73', '#332288', '#117733', '#88CCEE'];
const SLAM_COLORS = ['#D55E00', '#882255', '#AA4499'];
const EXPLORER_COLORS = ['#CC79A7', '#661100', '#999933', '#44AA99'];
const DRONE_EXPLORER_COLORS = ['#0072B2', '#6699CC', '#225555', '#4477AA'];

/** The colour of a team's dot in tables and legends. */
export function teamColor(team) {
  const name = teamKey(team);
  if (COLORS[name] && TEAM_LABEL[name]) return COLORS[name];
  const c = parseTeam(name);
  if (!c) return '#999';
  if (c.controller === 'explorer' && c.uavs > 0) return DRONE_EXPLORER_COLORS[(c.uavs * MAX_UGVS + c.ugvs) % DRONE_EXPLORER_COLORS.length];
  if (c.controller === 'explorer') return EXPLORER_COLORS[(c.ugvs - 1) % EXPLORER_COLORS.length];
  const palette = c.uavs === 0 ? SLAM_COLORS : DRONE_COLORS;
  return palette[(c.uavs * MAX_UGVS + c.ugvs) % palette.length];
}
