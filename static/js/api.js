// The REST and WebSocket API of the service (see /openapi.yaml). Same origin only.

/** An error answer of the API: `{"error": {"code", "message", "field"}}`. */
export class ApiError extends Error {
  constructor(status, code, message, field) {
    super(message);
    this.status = status;
    this.code = code;
    this.field = field || null;
  }
}

const TOKEN_KEY = 'sar-api-token';

/**
 * The API token of a server started with `--api-token` (sent as `Authorization: Bearer`);
 * kept for this browser tab only (sessionStorage), never in the page's URL.
 */
export function apiToken() {
  try {
    return sessionStorage.getItem(TOKEN_KEY) || '';
  } catch {
    return '';
  }
}

/** Remember (or, with '', forget) the API token for this tab. */
export function setApiToken(token) {
  try {
    if (token) sessionStorage.setItem(TOKEN_KEY, token);
    else sessionStorage.removeItem(TOKEN_KEY);
  } catch {
    // Storage disabled: the token lasts until the page is reloaded.
  }
}

async function request(method, path, body) {
  const init = { method, headers: { accept: 'application/json' } };
  const token = apiToken();
  if (token) init.headers.authorization = `Bearer ${token}`;
  if (body !== undefined) {
    init.headers['content-type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  let res;
  try {
    res = await fetch(path, init);
  } catch (e) {
    throw new ApiError(0, 'network', `The service is unreachable (${e.message}).`, null);
  }
  const text = await res.text();
  let json = null;
  if (text) {
    try {
      json = JSON.parse(text);
    } catch {
      json = null;
    }
  }
  if (!res.ok) {
    const err = (json && json.error) || {};
    throw new ApiError(
      res.status,
      err.code || `http_${res.status}`,
      err.message || `${method} ${path} answered ${res.status} ${res.statusText}`,
      err.field,
    );
  }
  return json;
}

/** GET a JSON resource. */
export const get = (path) => request('GET', path);
/** POST a JSON body. */
export const post = (path, body) => request('POST', path, body ?? {});
/** PATCH with a JSON body. */
export const patch = (path, body) => request('PATCH', path, body ?? {});

/** Every scenario the service knows (built-ins and stored), as an array of summaries. */
export async function listScenarios() {
  const r = await get('/api/scenarios');
  const items = Array.isArray(r) ? r : r.items || r.scenarios || [];
  return items.map((s) => (typeof s === 'string' ? { name: s } : s));
}

const scenarioCache = new Map();

/** The full data of one scenario (cached: scenarios are immutable once stored). */
export async function getScenario(name) {
  if (!scenarioCache.has(name)) {
    const p = get(`/api/scenarios/${encodeURIComponent(name)}`).then((r) =>
      r && r.arena ? r : r.scenario || r,
    );
    scenarioCache.set(name, p);
    p.catch(() => scenarioCache.delete(name));
  }
  return scenarioCache.get(name);
}

/** The scenario a mission ran: its inline spec, or the named scenario. */
export async function scenarioOfMission(mission) {
  const req = mission.request || {};
  if (req.scenario_spec) return req.scenario_spec;
  if (!mission.inline_scenario) {
    const name = req.scenario || mission.scenario || (mission.result && mission.result.scenario);
    try {
      return await getScenario(name);
    } catch {
      // Fall through: the live stream's snapshot carries the scenario of every mission.
    }
  }
  return scenarioFromLive(mission.id);
}

/** The scenario of a mission from the first (snapshot) message of its live stream. */
export function scenarioFromLive(id, timeoutMs = 10000) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(liveUrl(id));
    const timer = setTimeout(() => {
      ws.close();
      reject(new Error('no snapshot from the live stream'));
    }, timeoutMs);
    ws.addEventListener('message', (ev) => {
      clearTimeout(timer);
      ws.close();
      try {
        const msg = JSON.parse(ev.data);
        if (msg.scenario) resolve(msg.scenario);
        else reject(new Error('the snapshot has no scenario'));
      } catch (e) {
        reject(e);
      }
    });
    ws.addEventListener('error', () => {
      clearTimeout(timer);
      reject(new Error('the live stream is unreachable'));
    });
  });
}

/** WebSocket URL of a mission's live stream. */
export function liveUrl(id) {
  const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
  return `${proto}//${location.host}/api/missions/${encodeURIComponent(id)}/live`;
}

/** Fetch pages of a list endpoint until `max` items or no `next` cursor (bounded). */
export async function listAll(path, params, max = 2000) {
  const items = [];
  let next = null;
  for (let page = 0; page < 50 && items.length < max; page += 1) {
    const p = new URLSearchParams(params);
    p.set('limit', '500');
    if (next) p.set('next', next);
    const r = await get(`${path}?${p}`);
    items.push(...(r.missions || r.items || []));
    next = r.next;
    if (!next) break;
  }
  return items;
}

/**
 * Whether batch `id` is a sweep (`sweep`) or a batch (`batch`): the sweeps' listing (light:
 * no requests, no figures) names every sweep.
 */
export async function batchKind(id) {
  const r = await get('/api/sweeps');
  return (r.items || []).some((s) => s.id === id) ? 'sweep' : 'batch';
}
