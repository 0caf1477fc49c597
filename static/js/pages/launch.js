// Launch page: one mission, or a batch when repeats > 1 or several teams are chosen.
// A team is one of the study's two, the exploring ground robot (`explorer_ugv`), both
// of the study's, a team of several robots (k UAVs and m UGVs, sent by its name:
// `2uav_2ugv`, `slam_2ugv`, see teams.js), or for a batch a set of compositions.
// The numbers a user types (seed, repeats, time limit) are checked here first, so that
// the message is a sentence in the form's words ("Seed must be a whole number, 0 or
// more."); everything else is the API's: its `{"error": {field, message}}` is shown, in
// plain words (words.js), next to the field it names (a dotted path such as
// `scenario_spec.victims[0].position` is shown at the field of its first segment). Bad
// JSON says its line and column. The defaults are the service's (openapi.yaml:
// `time_limit_s` 600, `noise` true), the same as the sweep form's.

import { el, DETECTOR_LABEL, MAX_TIME_LIMIT_S, SERVICE_DEFAULTS, TEAM_LABEL } from '../util.js';
import { ApiError, apiToken, getScenario, listScenarios, post, setApiToken } from '../api.js';
import { ArenaView } from '../arena.js';
import { legend } from './common.js';
import { mountForm as mountSweepForm } from './sweeps.js';
import { COMMON_COMPOSITIONS, MAX_UAVS, MAX_UGVS, isDroneTeam, teamLabel, teamName } from '../teams.js';
import { fillControllers, floorFields, recordingField } from '../forms.js';
import { badJsonSentence, numberError, plainMessage, wholeNumberError } from '../words.js';


/** The label a user sees for each form field, used in the error sentences. */
const LABEL = {
  scenario: 'Scenario',
  scenario_spec: 'The custom scenario',
  team: 'Team',
  detector: 'The UAV victim detector',
  ugv_start: 'When the UGV sets off',
  ugv_planner: 'The UGV planner',
  uav_flight: 'The UAV flight',
  spotting: 'SLAM spotting',
  visit_order: 'Visit order',
  explorer_visit: 'When the explorer rescues',
  seed: 'Seed',
  repeats: 'Repeats',
  layouts: 'Layouts',
  noise: 'Sensor noise',
  field_noise: 'Field noise',
  time_limit_s: 'Time limit',
  pace: 'Pace',
  api_token: 'API token',
};

const CUSTOM = '__custom__';

/** Which form field shows an API error about `field`. */
function fieldOf(apiField) {
  const head = String(apiField || '').split(/[.[]/)[0];
  return (
    {
      scenario: 'scenario',
      scenarios: 'scenario',
      scenario_spec: 'scenario_spec',
      team: 'team',
      teams: 'team',
      detector: 'detector',
      ugv_start: 'ugv_start',
      ugv_planner: 'ugv_planner',
      uav_flight: 'uav_flight',
      spotting: 'spotting',
      visit_order: 'visit_order',
      explorer: 'explorer_visit',
      seed: 'seed',
      seeds: 'seed',
      seed_start: 'seed',
      count: 'repeats',
      layouts: 'layouts',
      noise: 'noise',
      field_noise: 'field_noise',
      time_limit_s: 'time_limit_s',
      pace: 'pace',
    }[head] || null
  );
}

function field(name, label, control, hint) {
  control.id = control.id || `f-${name}`;
  const err = el('div', { class: 'field-error', id: `err-${name}`, role: 'alert', 'data-field': name });
  control.setAttribute('aria-describedby', `err-${name}${hint ? ` hint-${name}` : ''}`);
  return el(
    'div',
    { class: 'field', 'data-field': name },
    el('label', { for: control.id }, label),
    control,
    hint ? el('div', { class: 'hint', id: `hint-${name}` }, hint) : null,
    err,
  );
}

function radioGroup(name, label, options, checked) {
  const err = el('div', { class: 'field-error', id: `err-${name}`, role: 'alert', 'data-field': name });
  return el(
    'fieldset',
    { class: 'field', 'data-field': name, style: 'border:0;padding:0;margin:0 0 12px' },
    el('legend', { class: 'label', style: 'font-weight:600;padding:0' }, label),
    el(
      'div',
      { class: 'radios' },
      options.map(([value, text]) =>
        el(
          'label',
          {},
          el('input', {
            type: 'radio',
            name,
            value,
            checked: value === checked,
            'aria-describedby': `err-${name}`,
          }),
          text,
        ),
      ),
    ),
    err,
  );
}

/**
 * The composition controls: UAV and UGV counts for one team of several robots, and a set
 * of compositions for a batch. `several()` is the chosen team's name, `mix()` the
 * checked compositions' names.
 */
function compositionControls() {
  const count = (name, lo, hi, value) =>
    el('select', { name, id: `f-${name}` }, Array.from({ length: hi - lo + 1 }, (_, i) => lo + i).map((k) => el('option', { value: k, selected: k === value }, String(k))));
  const uavSel = count('uavs', 0, MAX_UAVS, 2);
  const ugvSel = count('ugvs', 1, MAX_UGVS, 2);
  // Without drones, the ground robots run the study's SLAM controller or the explorer;
  // with drones, the study's drone-guided controller or the explorer.
  const ctlSel = el('select', { name: 'ugv_controller', id: 'f-ugv_controller' });
  fillControllers(ctlSel, Number(uavSel.value), 'drone_guided');
  const ctlField = el('div', { class: 'field' }, el('label', { for: 'f-ugv_controller' }, 'Ground robots run'), ctlSel);
  const nameOut = el('output', { id: 'team-name', for: 'f-uavs f-ugvs f-ugv_controller' });
  const several = () => teamName(Number(uavSel.value), Number(ugvSel.value), ctlSel.value);
  const showName = () => {
    const alone = Number(uavSel.value) === 0;
    fillControllers(ctlSel, Number(uavSel.value), ctlSel.value);
    nameOut.replaceChildren(el('code', {}, several()), ` — ${teamLabel(several())}${alone ? ` (no drones: ${ctlSel.value === 'explorer' ? 'exploring' : 'SLAM'} ground robots alone)` : ''}`);
  };
  uavSel.addEventListener('change', showName);
  ugvSel.addEventListener('change', showName);
  ctlSel.addEventListener('change', showName);
  showName();
  const severalBox = el(
    'div',
    { id: 'team-several', hidden: true },
    el(
      'div',
      { class: 'row' },
      el('div', { class: 'field' }, el('label', { for: 'f-uavs' }, 'UAVs'), uavSel),
      el('div', { class: 'field' }, el('label', { for: 'f-ugvs' }, 'UGVs'), ugvSel),
      ctlField,
    ),
    el('div', { class: 'hint', style: 'margin:-6px 0 12px' }, 'Team ', nameOut),
  );
  // Every kind: drone-guided, SLAM and exploring ground robots.
  const offered = [...COMMON_COMPOSITIONS.map(([k, m]) => [k, m, 'slam']), [0, 1, 'explorer'], [0, 2, 'explorer'], [1, 1, 'explorer']];
  const boxes = offered.map(([k, m, c]) => {
    const name = teamName(k, m, c);
    return el('input', { type: 'checkbox', name: 'composition', value: name, checked: name === 'uav_ugv' || name === '2uav_2ugv' });
  });
  const mixBox = el(
    'fieldset',
    { id: 'team-mix', hidden: true, style: 'border:0;padding:0;margin:0 0 12px' },
    el('legend', { class: 'label', style: 'font-weight:600;padding:0' }, 'Compositions (drones + ground robots; each compared with the first checked)'),
    el(
      'div',
      { class: 'radios' },
      boxes.map((b, i) => el('label', { title: teamLabel(b.value) }, b, `${offered[i][0]} + ${offered[i][1]}${offered[i][2] === 'explorer' ? ' explorer' : offered[i][0] === 0 ? ' SLAM' : ''}`, el('span', { class: 'small muted' }, ` ${b.value}`))),
    ),
  );
  return {
    severalBox,
    mixBox,
    several,
    // The drone teams first: a batch over compositions compares every team with the first.
    mix: () => {
      const names = boxes.filter((b) => b.checked).map((b) => b.value);
      return [...names.filter((n) => isDroneTeam(n)), ...names.filter((n) => !isDroneTeam(n))];
    },
    show(team) {
      severalBox.hidden = team !== 'several';
      mixBox.hidden = team !== 'mix';
    },
  };
}

/** The two modes of the page: one mission or a batch, or a sweep (`?mode=sweep`). */
function modeSwitch(current) {
  const link = (mode, text) =>
    el('a', { href: mode ? `#/launch?mode=${mode}` : '#/launch', class: 'btn', 'aria-current': (mode || 'mission') === current ? 'page' : null, id: `mode-${mode || 'mission'}` }, text);
  return el('nav', { class: 'toolbar', 'aria-label': 'Launch mode', style: 'margin-bottom:10px' }, link('', 'Mission or batch'), link('sweep', 'Sweep'));
}

/** Mount the page. */
export function mount(root, { params } = {}) {
  if (params && params.get('mode') === 'sweep') {
    root.append(modeSwitch('sweep'));
    mountSweepForm(root);
    return null;
  }
  root.append(modeSwitch('mission'));
  const scenarioSel = el('select', { name: 'scenario' }, el('option', { value: '' }, 'loading…'));
  const specArea = el('textarea', {
    name: 'scenario_spec',
    spellcheck: 'false',
    placeholder: '{"name": "my-arena", "arena": {...}, "victims": [...], ...}',
  });
  const specField = field('scenario_spec', 'Custom scenario (JSON)', specArea, 'The same format as GET /api/scenarios/{name}. Launch it as it is, or store it under its name for later runs.');
  const storeBtn = el('button', { type: 'button', id: 'store-scenario' }, 'Store as a named scenario');
  const storeNote = el('span', { class: 'small muted', role: 'status', id: 'store-note' });
  specField.append(el('div', { class: 'toolbar', style: 'margin-top:6px' }, storeBtn, storeNote));
  specField.hidden = true;

  const detectorSel = el(
    'select',
    { name: 'detector' },
    el('option', { value: 'frame' }, DETECTOR_LABEL.frame),
    el('option', { value: 'center_pixel' }, DETECTOR_LABEL.center_pixel),
    el('option', { value: 'supervisor', title: 'ORACLE: reports true positions' }, 'supervisor (ORACLE)'),
  );
  const ugvStartSel = el(
    'select',
    { name: 'ugv_start' },
    el('option', { value: 'on_report' }, 'on first report'),
    el('option', { value: 'after_search', title: 'After the UAV search, as in the study protocol' }, 'after search (study)'),
  );
  // The strong-baseline options beside the study's protocol (docs/fidelity.md).
  const plannerSel = el(
    'select',
    { name: 'ugv_planner' },
    el('option', { value: 'reference', title: 'The study: straight drive, blind detours' }, 'reference (study)'),
    el('option', { value: 'grid_astar', title: 'Grid A* over its own IR map' }, 'grid A* (better)'),
  );
  const flightSel = el(
    'select',
    { name: 'uav_flight' },
    el('option', { value: 'reference', title: 'The study: seeks each waypoint and passes it (swings off long lanes)' }, 'reference (study)'),
    el('option', { value: 'lane', title: 'Holds each lane, stops at each waypoint' }, 'lane (better)'),
  );
  const spottingSel = el(
    'select',
    { name: 'spotting' },
    el('option', { value: 'reference', title: 'The study: a victim 0.15 m ahead' }, 'reference (study)'),
    el('option', { value: 'ranged', title: 'Ranged from the camera image' }, 'ranged (better)'),
  );
  const visitSel = el(
    'select',
    { name: 'visit_order' },
    el('option', { value: 'fifo', title: 'First come, first served, as in the study' }, 'first come (study)'),
    el('option', { value: 'nearest', title: 'The nearest reported victim first' }, 'nearest (better)'),
  );
  // The explorer's rescue rule (its other options keep their defaults here; the API and
  // `sar --explorer` take them all, docs/baselines.md).
  const explorerVisitSel = el(
    'select',
    { name: 'explorer_visit' },
    el('option', { value: 'immediate', title: 'Break off exploring for each victim once believed' }, 'at once (default)'),
    el('option', { value: 'after_search', title: 'Explore until no frontier is left, then a shortest tour' }, 'after the search'),
  );
  const comps = compositionControls();
  const floor = floorFields('f', () => updateSubmitLabel());
  const recording = recordingField('f');
  const seedIn = el('input', { type: 'text', name: 'seed', inputmode: 'numeric', placeholder: 'random', autocomplete: 'off' });
  const repeatsIn = el('input', { type: 'number', name: 'repeats', min: 1, max: 1000, step: 1, value: 1 });
  const layoutsIn = el('input', { type: 'number', name: 'layouts', min: 0, max: 1000, step: 1, value: 0 });
  const limitIn = el('input', { type: 'number', name: 'time_limit_s', min: 1, max: MAX_TIME_LIMIT_S, step: 'any', value: SERVICE_DEFAULTS.time_limit_s });
  const noiseIn = el('input', { type: 'checkbox', name: 'noise', id: 'f-noise', checked: SERVICE_DEFAULTS.noise });
  // Field noise (openapi.yaml `FieldNoise`): each source on by default, acting with noise.
  const FIELD_SOURCES = [['tracks', 'track speed'], ['gusts', 'UAV gusts'], ['camera', 'camera pixels']];
  const fieldIns = FIELD_SOURCES.map(([k]) => el('input', { type: 'checkbox', name: `field_noise.${k}`, id: `f-field-${k}`, checked: true }));
  const tokenIn = el('input', { type: 'password', name: 'api_token', autocomplete: 'off', value: apiToken() });
  const tokenField = field('api_token', 'API token', tokenIn, 'This server was started with --api-token: launching needs it (kept for this tab only).');
  tokenField.hidden = !apiToken();
  const submit = el('button', { type: 'submit', class: 'primary' }, 'Launch mission');
  const formError = el('div', { class: 'form-error', role: 'alert', id: 'form-error' });
  const oracleNote = el(
    'div',
    { class: 'hint', hidden: true, id: 'oracle-note' },
    el('span', { class: 'oracle' }, 'ORACLE'),
    ' The supervisor detector reproduces the reference code: on any centre-pixel hit it reports the ',
    el('em', {}, 'true'),
    ' positions of all unreported victims. Use it only to reproduce the published numbers.',
  );

  const form = el(
    'form',
    { class: 'panel', novalidate: true, 'aria-labelledby': 'launch-title' },
    el('h1', { id: 'launch-title' }, 'Launch a mission'),
    el('div', { class: 'row' }, field('scenario', 'Scenario', scenarioSel), floor.node),
    el('div', { class: 'field-error', id: 'err-floor', role: 'alert', 'data-field': 'floor' }),
    specField,
    radioGroup(
      'team',
      'Team',
      [
        ['uav_ugv', TEAM_LABEL.uav_ugv],
        ['slam_ugv', TEAM_LABEL.slam_ugv],
        ['explorer_ugv', TEAM_LABEL.explorer_ugv],
        ['both', 'drone team vs the study’s ground robot (uav_ugv vs slam_ugv, a comparison batch)'],
        ['several', 'team of several…'],
        ['mix', 'several compositions (batch)'],
      ],
      'uav_ugv',
    ),
    comps.severalBox,
    comps.mixBox,
    el('div', { class: 'row' }, field('detector', 'UAV victim detector', detectorSel), field('ugv_start', 'UGV sets off', ugvStartSel)),
    oracleNote,
    el(
      'div',
      { class: 'row' },
      field('ugv_planner', 'UGV planner', plannerSel),
      field('uav_flight', 'UAV flight', flightSel),
      field('spotting', 'SLAM spotting', spottingSel),
      field('visit_order', 'Visit order', visitSel),
      field('explorer_visit', 'Explorer rescues', explorerVisitSel),
    ),
    el('div', { class: 'hint', style: 'margin:-6px 0 10px' }, '“study”: as published; “better”: a stronger baseline (hover for details).'),
    el(
      'div',
      { class: 'row tight' },
      field('seed', 'Seed', seedIn, 'Blank: random (a batch: 0).'),
      field('repeats', 'Repeats', repeatsIn, '> 1: a batch of seeds.'),
      field('layouts', 'Layouts', layoutsIn, '> 0: each team on N floors.'),
    ),
    radioGroup(
      'pace',
      'Pace (for watching one mission; batches run as fast as possible)',
      [
        ['', 'as fast as possible'],
        ['1', '1× real time'],
        ['10', '10×'],
      ],
      '10',
    ),
    el(
      'div',
      { class: 'row' },
      field('time_limit_s', 'Time limit (simulated s)', limitIn),
      recording.node,
      el(
        'div',
        { class: 'field', 'data-field': 'noise' },
        el('span', { class: 'label' }, 'Noise'),
        el(
          'div',
          { class: 'checks', 'data-field': 'field_noise' },
          el('label', { for: 'f-noise', class: 'check', title: 'Seeded sensor noise (IR, GPS, compass, IMU), as in the study.' }, noiseIn, 'sensor'),
          el('span', { class: 'hint', title: 'Field noise: track speed errors, gusts on the UAVs, camera pixel noise; each acts only with sensor noise on.' }, 'field:'),
          ...FIELD_SOURCES.map(([k, label], i) => el('label', { for: `f-field-${k}`, class: 'check', title: label }, fieldIns[i], k)),
        ),
        el('div', { class: 'field-error', id: 'err-noise', role: 'alert' }),
        el('div', { class: 'field-error', id: 'err-field_noise', role: 'alert' }),
      ),
    ),
    tokenField,
    el('div', { class: 'submit-bar' }, formError, submit),
  );

  const previewCanvas = el('canvas', { class: 'arena', role: 'img', 'aria-label': 'Map preview of the selected scenario' });
  const previewInfo = el('div', { class: 'muted small' });
  const preview = el(
    'section',
    { class: 'panel', id: 'map-preview', 'aria-labelledby': 'preview-title' },
    el('h2', { id: 'preview-title' }, 'Map preview'),
    el('div', { class: 'canvas-wrap' }, previewCanvas),
    previewInfo,
    legend(),
  );
  root.append(el('div', { class: 'launch' }, form, preview));
  const view = new ArenaView(previewCanvas, { maxHeightPx: 520 });

  let alive = true;
  const team = () => form.querySelector('input[name="team"]:checked').value;
  /** The names of the teams to run. */
  const teams = () => {
    const t = team();
    if (t === 'both') return ['uav_ugv', 'slam_ugv'];
    if (t === 'several') return [comps.several()];
    if (t === 'mix') return comps.mix();
    return [t];
  };
  const pace = () => form.querySelector('input[name="pace"]:checked').value;

  function clearErrors() {
    formError.textContent = '';
    recording.clear();
    for (const e of form.querySelectorAll('.field-error')) e.textContent = '';
    for (const e of form.querySelectorAll('[aria-invalid]')) e.removeAttribute('aria-invalid');
  }

  function showError(err) {
    // Over the recording budget: the rate that fits, offered.
    if (err instanceof ApiError && /frame_rate_hz$/.test(String(err.field || '')) && recording.offer(err.message)) return;
    if (err instanceof ApiError && err.status === 401) {
      tokenField.hidden = false;
      form.querySelector('#err-api_token').textContent = apiToken()
        ? 'This token was not accepted: check it with whoever started the server (its --api-token).'
        : 'This server needs an API token to launch missions: paste the one it was started with (--api-token).';
      tokenIn.setAttribute('aria-invalid', 'true');
      tokenIn.focus();
      return;
    }
    const name = err instanceof ApiError ? fieldOf(err.field) : null;
    const slot = name && form.querySelector(`#err-${name}`);
    if (slot && !slot.closest('[hidden]')) {
      // A nested path (`scenario_spec.victims[0].position`) keeps its inner part.
      const inner = String(err.field || '').replace(/^[^.[]+\.?/, '');
      slot.textContent = err.code === 'plain' ? err.message : plainMessage(err.message, LABEL[name] || name, inner);
      const ctl = form.querySelector(`[name="${name}"]`);
      if (ctl) {
        ctl.setAttribute('aria-invalid', 'true');
        ctl.focus();
      }
    } else {
      formError.textContent = err.field ? plainMessage(err.message, `The field ${err.field}`) : err.message;
    }
  }

  /** The form's own checks of what was typed: the first problem, as an error, or null. */
  function checkTyped() {
    const problems = [
      ['seed', wholeNumberError(seedIn.value, 'Seed', { optional: true, max: 2 ** 53 })],
      ['repeats', wholeNumberError(repeatsIn.value, 'Repeats', { min: 1, max: 1000 })],
      ['layouts', wholeNumberError(layoutsIn.value, 'Layouts', { min: 0, max: 1000 })],
      ['time_limit_s', limitIn.value.trim() === '' ? null : numberError(limitIn.value, 'Time limit', { min: 0, max: MAX_TIME_LIMIT_S, unit: 's' })],
    ].filter(([, m]) => m);
    for (const [name, message] of problems) {
      const slot = form.querySelector(`#err-${name}`);
      slot.textContent = message;
      form.querySelector(`[name="${name}"]`).setAttribute('aria-invalid', 'true');
    }
    if (problems.length) form.querySelector(`[name="${problems[0][0]}"]`).focus();
    return problems.length > 0;
  }

  function updateSubmitLabel() {
    const n = Math.max(1, Math.floor(Number(repeatsIn.value) || 1));
    const layouts = Math.max(0, Math.floor(Number(layoutsIn.value) || 0));
    const ts = teams();
    comps.show(team());
    const made = floor.value();
    const floors = made ? (made.layouts ? made.layouts.count : 1) : Math.max(1, layouts);
    const batch = n > 1 || ts.length > 1 || layouts > 0 || floors > 1;
    const total = n * ts.length * floors;
    submit.textContent = batch ? `Launch batch of ${total} missions` : 'Launch mission';
  }

  async function showPreview() {
    const name = scenarioSel.value;
    specField.hidden = name !== CUSTOM;
    if (name === CUSTOM) {
      // Only the pasted scenario is drawn: never the last named one.
      previewCanvas.hidden = true;
      preview.dataset.shows = '';
      if (!specArea.value.trim()) {
        previewInfo.textContent = 'Paste a scenario as JSON to see it here.';
        return;
      }
      try {
        const spec = JSON.parse(specArea.value);
        if (spec && spec.arena && Array.isArray(spec.arena.size)) {
          previewCanvas.hidden = false;
          view.setScenario(spec);
          preview.dataset.shows = spec.name || 'custom';
          previewInfo.textContent = describe(spec);
        } else {
          previewInfo.textContent = 'The JSON has no arena to draw yet.';
        }
      } catch (e) {
        previewInfo.textContent = badJsonSentence(e, specArea.value);
      }
      return;
    }
    previewCanvas.hidden = false;
    if (!name) return;
    try {
      const s = await getScenario(name);
      if (!alive || scenarioSel.value !== name) return;
      view.setScenario(s);
      preview.dataset.shows = name;
      previewInfo.textContent = describe(s);
    } catch (e) {
      previewInfo.textContent = `Could not load ${name}: ${e.message}`;
    }
  }

  function loadScenarios(select) {
    return listScenarios()
      .then((list) => {
        if (!alive) return;
        scenarioSel.replaceChildren(
          ...list.map((s) => el('option', { value: s.name }, s.builtin === false ? `${s.name} (stored)` : s.name)),
          el('option', { value: CUSTOM }, 'Custom (paste JSON)…'),
        );
        if (select) scenarioSel.value = select;
        showPreview();
      })
      .catch((e) => {
        scenarioSel.replaceChildren(el('option', { value: CUSTOM }, 'Custom (paste JSON)…'));
        formError.textContent = `Could not list scenarios: ${e.message}`;
        showPreview();
      });
  }
  loadScenarios();

  // POST /api/scenarios: validated by the service; its error names a path inside the
  // scenario (e.g. `victims[0].position`), shown under the JSON box.
  storeBtn.addEventListener('click', async () => {
    clearErrors();
    storeNote.textContent = '';
    if (!tokenField.hidden) setApiToken(tokenIn.value.trim());
    const slot = form.querySelector('#err-scenario_spec');
    let spec;
    try {
      spec = JSON.parse(specArea.value);
    } catch (e) {
      slot.textContent = badJsonSentence(e, specArea.value);
      specArea.setAttribute('aria-invalid', 'true');
      return;
    }
    storeBtn.disabled = true;
    try {
      await post('/api/scenarios', spec);
      storeNote.textContent = `Stored as “${spec.name}”.`;
      await loadScenarios(spec.name);
    } catch (e) {
      if (e instanceof ApiError && e.status === 401) {
        showError(e);
      } else {
        const inner = String(e.field || '').replace(/^scenario_spec\.?/, '');
        slot.textContent = plainMessage(e.message, 'The scenario', inner);
        specArea.setAttribute('aria-invalid', 'true');
        specArea.focus();
      }
    } finally {
      storeBtn.disabled = false;
    }
  });

  scenarioSel.addEventListener('change', showPreview);
  specArea.addEventListener('input', showPreview);
  detectorSel.addEventListener('change', () => {
    oracleNote.hidden = detectorSel.value !== 'supervisor';
  });
  repeatsIn.addEventListener('input', updateSubmitLabel);
  layoutsIn.addEventListener('input', updateSubmitLabel);
  form.addEventListener('change', updateSubmitLabel);

  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    clearErrors();
    if (!tokenField.hidden) setApiToken(tokenIn.value.trim());
    if (checkTyped()) return;
    const body = {};
    if (scenarioSel.value === CUSTOM) {
      try {
        body.scenario_spec = JSON.parse(specArea.value);
      } catch (e) {
        showError(new ApiError(0, 'plain', badJsonSentence(e, specArea.value), 'scenario_spec'));
        return;
      }
    } else {
      body.scenario = scenarioSel.value;
    }
    body.detector = detectorSel.value;
    if (ugvStartSel.value !== 'on_report') body.ugv_start = ugvStartSel.value;
    if (plannerSel.value !== 'reference') body.ugv_planner = plannerSel.value;
    if (flightSel.value !== 'reference') body.uav_flight = flightSel.value;
    if (spottingSel.value !== 'reference') body.spotting = spottingSel.value;
    if (visitSel.value !== 'fifo') body.visit_order = visitSel.value;
    if (explorerVisitSel.value !== 'immediate') body.explorer = { visit: explorerVisitSel.value };
    body.noise = noiseIn.checked;
    // Sent only when a source is switched off (absent: the service's default, all on).
    if (fieldIns.some((f) => !f.checked)) body.field_noise = Object.fromEntries(FIELD_SOURCES.map(([k], i) => [k, fieldIns[i].checked]));
    const limit = limitIn.value.trim();
    if (limit !== '') body.time_limit_s = Number(limit);
    if (pace()) body.pace = Number(pace());
    // The seed goes to the API as typed (a number when it is an integer literal) so that
    // the API, not the page, decides what is valid and says so.
    const seedText = seedIn.value.trim();
    const seed = /^-?\d+$/.test(seedText) && Number.isSafeInteger(Number(seedText)) ? Number(seedText) : seedText;
    const n = Number(repeatsIn.value.trim());
    const layouts = Number(layoutsIn.value.trim() || 0);
    const ts = teams();
    if (!ts.length) {
      form.querySelector('#err-team').textContent = 'Choose at least one composition.';
      return;
    }
    if (recording.value() !== null) body.frame_rate_hz = recording.value();
    const made = floor.value();
    if (made && made.problem) {
      form.querySelector('#err-floor').textContent = made.problem[1];
      return;
    }
    submit.disabled = true;
    try {
      if (made && (n > 1 || ts.length > 1 || made.layouts)) {
        // A generated floor with several runs: a sweep without axes, one point over the
        // floor's layouts, compared pair by pair (its page leads with the verdict).
        const { pace: _pace, scenario: _scenario, scenario_spec: _spec, ...common } = body;
        const base = { ...common, generator: made.generator, ...(made.layouts ? { layouts: made.layouts } : {}) };
        const sweep = await post('/api/sweeps', { base, teams: ts, count: n, ...(seedText !== '' ? { seed_start: seed } : {}) });
        location.hash = `#/sweeps/${sweep.id}`;
        return;
      }
      if (made) {
        // One mission on the generated floor: its scenario, sent inline.
        delete body.scenario;
        body.scenario_spec = await post('/api/generator', made.generator);
      }
      if (n === 1 && ts.length === 1 && layouts === 0) {
        if (seedText !== '') body.seed = seed;
        const m = await post('/api/missions', { ...body, team: ts[0] });
        location.hash = `#/live/${m.id}`;
      } else {
        // A batch has no pace (batches run as fast as possible) and runs consecutive
        // seeds from `seed_start` (the API's default, 0, when the seed is blank).
        const { pace: _pace, ...common } = body;
        const batch = { ...common, teams: ts, count: n };
        if (layouts > 0) batch.layouts = { count: layouts };
        if (seedText !== '') batch.seed_start = seed;
        const b = await post('/api/batches', batch);
        location.hash = `#/compare?batch=${encodeURIComponent(b.id)}`;
      }
    } catch (e) {
      showError(e);
    } finally {
      submit.disabled = false;
    }
  });

  return () => {
    alive = false;
    view.destroy();
  };
}

function describe(s) {
  const rocks = (s.obstacles || []).filter((o) => o.kind === 'rock').length;
  const boxes = (s.obstacles || []).filter((o) => o.kind === 'box').length;
  const [w, h] = s.arena.size;
  const plural = (n, one, many) => `${n} ${n === 1 ? one : many}`;
  const nv = (s.victims || []).length;
  return `${s.description || s.name} — ${w} × ${h} m, ${plural(rocks, 'rock', 'rocks')}, ${plural(boxes, 'box', 'boxes')}, ${plural(nv, 'victim', 'victims')}.`;
}
