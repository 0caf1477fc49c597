// Form parts the Launch page's modes and the sweep form share, so that a planner asks the
// same question the same way everywhere:
//
// - `teamPicker`: any number of teams, each of kinds and counts — drones 0–4, ground
//   robots 1–4 and, for a team without drones, what its ground robots run (the study's
//   SLAM robot or the explorer) — named as the API spells them (`uav_ugv`,
//   `explorer_2ugv`, …), and the team the others are compared with.
// - `floorFields`: a built-in or stored scenario as it is, or a floor generated from the
//   form: arena side, victims as a range, rocks (as a count, its density shown), and the
//   number of layouts drawn of it.
// - `recordingField`: the frame rate the missions record at, and the rate the server's
//   recording budget allows when it refuses one (`…; frame_rate_hz ≤ R fits`), offered
//   as a button that applies it.

import { el } from './util.js';
import { MAX_UAVS, MAX_UGVS, controllersFor, isDroneTeam, teamLabel, teamName } from './teams.js';

const count = (name, lo, hi, value, label) =>
  el('select', { name, 'aria-label': label }, Array.from({ length: hi - lo + 1 }, (_, i) => lo + i).map((k) => el('option', { value: k, selected: k === value }, String(k))));

/**
 * Fill a "ground robots run" select with the controllers a team of `uavs` drones offers,
 * `controller` chosen (its kind's own when it is not offered there); unchanged when it
 * already offers them.
 */
export function fillControllers(select, uavs, controller) {
  const { choices, value } = controllersFor(uavs, controller);
  const have = [...select.options].map((o) => o.value);
  if (have.join() !== Object.keys(choices).join()) {
    select.replaceChildren(...Object.entries(choices).map(([v, t]) => el('option', { value: v }, t)));
  }
  select.value = value;
}

/**
 * Teams chosen by kind and count. `initial`: `[[drones, ground robots, controller], …]`;
 * `max`: most teams (1: a single team, no reference). Controls are named
 * `{prefix}-uavs-{i}`, `{prefix}-ugvs-{i}`, `{prefix}-controller-{i}`; the reference select
 * `{prefix}-reference`; each row's name is `[data-team-name]`.
 * @returns {{node: HTMLElement, teams: () => string[], reference: () => ?string, focus: () => void}}
 */
export function teamPicker(prefix, initial, { max = 6, onchange = () => {} } = {}) {
  const rows = [];
  const list = el('div', { class: 'team-rows', id: `${prefix}-teams` });
  const refSel = el('select', { name: `${prefix}-reference`, id: `${prefix}-reference` });
  const refField = el('label', { class: 'inline', hidden: max < 2 }, 'Compare every team with ', refSel);
  const addBtn = el('button', { type: 'button', id: `${prefix}-add-team`, hidden: max < 2 }, 'Add a team');
  const changed = () => {
    rows.forEach((r, i) => r.rename(i));
    const names = rows.map((r) => r.name());
    const keep = refSel.value;
    const drone = names.find((n) => isDroneTeam(n));
    refSel.replaceChildren(...names.map((n) => el('option', { value: n }, `${teamLabel(n)} (${n})`)));
    refSel.value = names.includes(keep) ? keep : drone || names[0] || '';
    addBtn.disabled = rows.length >= max;
    onchange();
  };
  const addRow = ([uavs, ugvs, controller] = [0, 1, 'slam']) => {
    const uavSel = count('', 0, MAX_UAVS, uavs, 'drones');
    const ugvSel = count('', 1, MAX_UGVS, ugvs, 'ground robots');
    const ctlSel = el('select', { 'aria-label': 'ground robots run' });
    fillControllers(ctlSel, uavs, controller);
    const out = el('output', { 'data-team-name': '' });
    const remove = el('button', { type: 'button', class: 'small', 'aria-label': 'remove this team', hidden: max < 2 }, '×');
    const name = () => teamName(Number(uavSel.value), Number(ugvSel.value), ctlSel.value);
    const node = el('div', { class: 'toolbar team-row', style: 'margin:0 0 6px' },
      el('label', { class: 'inline' }, 'drones ', uavSel),
      el('label', { class: 'inline' }, 'ground robots ', ugvSel),
      el('label', { class: 'inline ctl' }, 'ground robots run ', ctlSel),
      out, remove);
    const row = {
      node,
      name,
      rename(i) {
        uavSel.name = `${prefix}-uavs-${i}`;
        ugvSel.name = `${prefix}-ugvs-${i}`;
        ctlSel.name = `${prefix}-controller-${i}`;
        // With drones the ground robots are drone-guided or explorers; without, SLAM or
        // explorers.
        fillControllers(ctlSel, Number(uavSel.value), ctlSel.value);
        out.dataset.teamName = name();
        out.replaceChildren(el('code', {}, name()), ` — ${teamLabel(name())}`);
        remove.disabled = rows.length < 2;
      },
    };
    for (const s of [uavSel, ugvSel, ctlSel]) s.addEventListener('change', changed);
    remove.addEventListener('click', () => {
      rows.splice(rows.indexOf(row), 1);
      node.remove();
      changed();
    });
    rows.push(row);
    list.append(node);
  };
  for (const t of initial) addRow(t);
  addBtn.addEventListener('click', () => {
    addRow([0, 1, 'explorer']);
    changed();
  });
  changed();
  return {
    node: el('div', { class: 'team-picker' }, list, el('div', { class: 'toolbar', style: 'margin:0' }, addBtn, refField)),
    teams: () => [...new Set(rows.map((r) => r.name()))],
    duplicates: () => rows.length !== new Set(rows.map((r) => r.name())).size,
    reference: () => (max < 2 ? null : refSel.value || null),
    focus: () => rows[0] && rows[0].node.querySelector('select').focus(),
  };
}

/** Bounds of the generated floor's fields (the service's: `ARENA_SIDE_RANGE`, `MAX_GENERATED`). */
export const FLOOR_LIMITS = { side: [2, 50], victims: [1, 500], rocks: [0, 500], layouts: [1, 1000] };

/**
 * The floor: a scenario as it is, or one generated from the form. Controls are named
 * `{prefix}-floor` (`scenario` or `generate`), `{prefix}-arena`, `{prefix}-victims-lo`,
 * `{prefix}-victims-hi`, `{prefix}-rocks`, `{prefix}-layouts`.
 * `value()`: null for the scenario as it is, else `{generator, layouts, problem}` where
 * `generator` is the API's `GeneratorRequest` and `layouts` a `LayoutsRequest` or null
 * (one layout of a fixed victim count is the generated floor itself), and `problem` the
 * first field at fault, as `[name, sentence]`, or null.
 */
export function floorFields(prefix, onchange = () => {}) {
  const num = (name, value, attrs = {}) => el('input', { type: 'number', name: `${prefix}-${name}`, id: `${prefix}-${name}`, value, style: 'width:5em', ...attrs });
  const kind = el('select', { name: `${prefix}-floor`, id: `${prefix}-floor` }, el('option', { value: 'scenario' }, 'the scenario as it is'), el('option', { value: 'generate' }, 'a floor generated here'));
  const side = num('arena', 12, { min: 2, max: 50, step: 'any' });
  const vlo = num('victims-lo', 3, { min: 1, max: 500, step: 1 });
  const vhi = num('victims-hi', 5, { min: 1, max: 500, step: 1 });
  const rocks = num('rocks', 30, { min: 0, max: 500, step: 1 });
  const layouts = num('layouts', 10, { min: 1, max: 1000, step: 1 });
  const density = el('span', { class: 'small muted', id: `${prefix}-density` });
  const showDensity = () => {
    const s = Number(side.value);
    const r = Number(rocks.value);
    density.textContent = s > 0 && r >= 0 ? `${(r / (s * s) * 100).toFixed(1)} rocks per 100 m²` : '';
  };
  const box = el('div', { class: 'toolbar floor-fields', hidden: true, style: 'margin:0' },
    el('label', { class: 'inline' }, 'arena side, m ', side),
    el('label', { class: 'inline' }, 'victims from ', vlo), el('label', { class: 'inline' }, 'to ', vhi),
    el('label', { class: 'inline' }, 'rocks ', rocks), density,
    el('label', { class: 'inline' }, 'layouts ', layouts));
  const show = () => {
    box.hidden = kind.value !== 'generate';
    showDensity();
  };
  const update = () => {
    show();
    onchange();
  };
  for (const c of [kind, side, vlo, vhi, rocks, layouts]) c.addEventListener('input', update);
  kind.addEventListener('change', update);
  show();
  const whole = (v, [lo, hi]) => /^\d+$/.test(String(v).trim()) && Number(v) >= lo && Number(v) <= hi;
  return {
    node: el('div', { class: 'field floor', 'data-field': `${prefix}-floor` }, el('label', { for: `${prefix}-floor` }, 'Floor'), kind, box),
    controls: { kind, side, vlo, vhi, rocks, layouts },
    value() {
      if (kind.value !== 'generate') return null;
      const s = Number(side.value);
      const [lo, hi] = [Number(vlo.value), Number(vhi.value)];
      let problem = null;
      if (!(Number.isFinite(s) && s >= FLOOR_LIMITS.side[0] && s <= FLOOR_LIMITS.side[1])) problem = ['arena', `The arena side must be ${FLOOR_LIMITS.side[0]} to ${FLOOR_LIMITS.side[1]} m.`];
      else if (!whole(vlo.value, FLOOR_LIMITS.victims)) problem = ['victims-lo', 'Victims must be a whole number, 1 or more.'];
      else if (!whole(vhi.value, FLOOR_LIMITS.victims) || hi < lo) problem = ['victims-hi', `The most victims must be a whole number, at least ${lo}.`];
      else if (!whole(rocks.value, FLOOR_LIMITS.rocks)) problem = ['rocks', `Rocks must be a whole number, 0 to ${FLOOR_LIMITS.rocks[1]}.`];
      else if (!whole(layouts.value, FLOOR_LIMITS.layouts)) problem = ['layouts', `Layouts must be a whole number, 1 to ${FLOOR_LIMITS.layouts[1]}.`];
      const n = Number(layouts.value);
      const r = Number(rocks.value);
      return {
        problem,
        generator: { arena_size_m: s, rocks: r, victims: lo, seed: 0 },
        layouts: n === 1 && lo === hi ? null : { count: n, victims: [lo, hi], rocks: [r, r] },
      };
    },
  };
}

/** The rate a budget refusal offers (`…; frame_rate_hz ≤ R fits`), or null. */
export function fittingRate(message) {
  const m = /frame_rate_hz ≤ ([0-9.eE+-]+) fits/.exec(String(message || ''));
  return m && Number.isFinite(Number(m[1])) ? Number(m[1]) : null;
}

/**
 * The recording's frame rate (`{prefix}-frame-rate`, blank: the server's), and where a
 * budget refusal is answered: `offer(message)` shows the rate that fits with a button
 * applying it (returns whether it did).
 */
export function recordingField(prefix) {
  const rate = el('input', { type: 'number', name: `${prefix}-frame-rate`, id: `${prefix}-frame-rate`, min: 0.001, max: 125, step: 'any', placeholder: 'server’s', style: 'width:6em', 'aria-describedby': `${prefix}-frame-rate-note` });
  // Record none (`frame_rate_hz` 0): no replay, but any question fits the budget.
  const none = el('input', { type: 'checkbox', name: `${prefix}-record-none`, id: `${prefix}-record-none` });
  const note = el('div', { class: 'field-error', id: `${prefix}-frame-rate-note`, role: 'alert' });
  const sync = () => {
    rate.disabled = none.checked;
  };
  none.addEventListener('change', () => {
    sync();
    note.replaceChildren();
  });
  return {
    node: el('div', { class: 'field', 'data-field': 'frame_rate_hz' },
      el('label', { class: 'inline', title: 'Each mission records its robots this often for its replay; the server bounds a mission’s and a batch’s recording.' }, 'record at ', rate, ' Hz'),
      el('label', { class: 'check', for: `${prefix}-record-none`, title: 'Record no frames: no replay or MCAP, the results and comparisons as usual; fits any recording budget.' }, none, 'record none'),
      note),
    input: rate,
    value: () => (none.checked ? 0 : rate.value.trim() === '' ? null : Number(rate.value)),
    clear: () => note.replaceChildren(),
    offer(message) {
      const r = fittingRate(message);
      const off = el('button', { type: 'button', id: `${prefix}-record-none-btn` }, 'Record none');
      off.addEventListener('click', () => {
        none.checked = true;
        sync();
        note.replaceChildren('Recording off (no replay): launch again.');
      });
      if (r === null) {
        if (!/frame_rate_hz/.test(String(message || ''))) return false;
        note.replaceChildren('The recording would be larger than this server allows at any rate; without a replay it fits. ', off);
      } else {
        const apply = el('button', { type: 'button', id: `${prefix}-apply-rate`, 'data-rate': r }, `Record at ${r} Hz`);
        apply.addEventListener('click', () => {
          rate.value = String(r);
          none.checked = false;
          sync();
          note.replaceChildren(`Frame rate set to ${r} Hz: launch again.`);
        });
        note.replaceChildren(`The recording would be larger than this server allows; at most ${r} Hz fits this question, or record none. `, apply, ' ', off);
      }
      rate.setAttribute('aria-invalid', 'true');
      return true;
    },
  };
}
