// Sites page (#/sites, #/sites/{name}): import a site (a ROS map's YAML with its image, a
// Webots .wbt or a MovingAI .map) with POST /api/scenarios/import, see it drawn — walls,
// unknown space, floor, victims, start poses and the drone's coverage path — and launch a
// comparison of the drone team against both ground-only teams on it (POST /api/batches,
// then the Compare page follows the batch). The stored sites are the stored scenarios
// whose walls the importer named (`wall`, `unknown`).

import { el, COLORS } from '../util.js';
import { ApiError, apiToken, getScenario, listScenarios, post } from '../api.js';

const TEAMS = ['uav_ugv', 'slam_ugv', 'explorer_ugv'];

/** Is this scenario an imported site (boxes the importer named)? */
export function isSite(s) {
  return (s.obstacles || []).some((o) => o.kind === 'box' && (o.name === 'wall' || o.name === 'unknown'));
}

/** POST the form's files and options as multipart; the API's error is thrown as ApiError. */
async function upload(form) {
  const headers = { accept: 'application/json' };
  const token = apiToken();
  if (token) headers.authorization = `Bearer ${token}`;
  let res;
  try {
    res = await fetch('/api/scenarios/import', { method: 'POST', headers, body: form });
  } catch (e) {
    throw new ApiError(0, 'network', `The service is unreachable (${e.message}).`, null);
  }
  const json = await res.json().catch(() => null);
  if (!res.ok) {
    const err = (json && json.error) || {};
    throw new ApiError(res.status, err.code || `http_${res.status}`, err.message || res.statusText, err.field);
  }
  return json;
}

/**
 * Draw a scenario on a canvas at true aspect: floor, walls (dark), unknown space (hatched),
 * other boxes, rocks, victims (green), the UGV start (orange square), the UAV start (blue
 * triangle) and the coverage path (blue line). What was drawn is returned, for tests.
 */
export function drawSite(canvas, s) {
  const [cx, cy] = s.arena.center;
  const [sx, sy] = s.arena.size;
  const width = canvas.clientWidth || 640;
  const scale = width / sx;
  canvas.width = Math.round(width);
  canvas.height = Math.round(sy * scale);
  const ctx = canvas.getContext('2d');
  const X = (x) => (x - (cx - sx / 2)) * scale;
  const Y = (y) => (cy + sy / 2 - y) * scale;
  ctx.fillStyle = '#3a3a3c';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  const counts = { wall: 0, unknown: 0, box: 0, rock: 0, victims: 0, path: 0 };
  const rect = (o, fill) => {
    ctx.save();
    ctx.translate(X(o.position[0]), Y(o.position[1]));
    ctx.rotate(-(o.yaw || 0));
    ctx.fillStyle = fill;
    ctx.fillRect((-o.size[0] / 2) * scale, (-o.size[1] / 2) * scale, Math.max(1, o.size[0] * scale), Math.max(1, o.size[1] * scale));
    ctx.restore();
  };
  for (const o of s.obstacles || []) {
    if (o.kind === 'box') {
      const kind = o.name === 'wall' ? 'wall' : o.name === 'unknown' ? 'unknown' : 'box';
      counts[kind] += 1;
      rect(o, kind === 'wall' ? '#111' : kind === 'unknown' ? '#77777c' : '#9a9a9a');
    } else {
      counts.rock += 1;
      ctx.fillStyle = '#8a8a80';
      ctx.beginPath();
      ctx.arc(X(o.position[0]), Y(o.position[1]), Math.max(2, 0.2 * o.scale * scale * 0.3), 0, 2 * Math.PI);
      ctx.fill();
    }
  }
  const path = s.uav_waypoints || [];
  if (path.length) {
    ctx.strokeStyle = COLORS.uav;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    path.forEach((p, i) => (i ? ctx.lineTo(X(p[0]), Y(p[1])) : ctx.moveTo(X(p[0]), Y(p[1]))));
    ctx.stroke();
    counts.path = path.length;
  }
  for (const v of s.victims || []) {
    counts.victims += 1;
    ctx.fillStyle = COLORS.victim;
    ctx.beginPath();
    ctx.arc(X(v.position[0]), Y(v.position[1]), Math.max(4, 0.15 * scale), 0, 2 * Math.PI);
    ctx.fill();
  }
  const g = s.ugv_start.position;
  ctx.fillStyle = COLORS.ugv;
  ctx.fillRect(X(g[0]) - 5, Y(g[1]) - 5, 10, 10);
  const u = s.uav_start.position;
  ctx.fillStyle = COLORS.uav;
  ctx.beginPath();
  ctx.moveTo(X(u[0]), Y(u[1]) - 8);
  ctx.lineTo(X(u[0]) + 7, Y(u[1]) + 5);
  ctx.lineTo(X(u[0]) - 7, Y(u[1]) + 5);
  ctx.closePath();
  ctx.fill();
  Object.assign(canvas.dataset, {
    walls: counts.wall,
    unknown: counts.unknown,
    victims: counts.victims,
    pathPoints: counts.path,
    arena: `${sx}x${sy}`,
  });
  return counts;
}

function field(label, input, hint) {
  return el('label', { class: 'field' }, el('span', {}, label), input, hint ? el('small', {}, hint) : null);
}

export function mount(root, { arg, isCurrent }) {
  const message = el('p', { class: 'message', role: 'status', 'aria-live': 'polite' });
  const files = el('input', { type: 'file', name: 'file', multiple: true, accept: '.yaml,.yml,.pgm,.png,.wbt,.map' });
  const victims = el('input', { type: 'number', name: 'victims', min: 1, max: 100, placeholder: 'the file’s' });
  const seed = el('input', { type: 'number', name: 'seed', min: 0, value: 0 });
  const name = el('input', { type: 'text', name: 'name', placeholder: 'the file’s name' });
  const wallHeight = el('input', { type: 'number', name: 'wall_height', step: 0.1, min: 0.1, placeholder: '0.6' });
  const cellM = el('input', { type: 'number', name: 'cell_m', step: 0.05, min: 0.05, placeholder: '0.25 (MovingAI)' });
  const submit = el('button', { type: 'submit', class: 'btn primary' }, 'Import site');
  const form = el(
    'form',
    { class: 'card', id: 'site-import' },
    el('h2', {}, 'Import a site'),
    el('p', {}, 'A ROS map (its .yaml and the image it names, together), a Webots world (.wbt) or a MovingAI grid (.map). See docs/sites.md.'),
    field('Files', files),
    field('Victims', victims, 'Placed by seed on reachable floor; needed when the file has none.'),
    field('Seed', seed),
    field('Name', name),
    field('Wall height, m', wallHeight),
    field('Cell size, m', cellM),
    submit,
    message,
  );
  const list = el('ul', { class: 'site-list' });
  const title = el('h2', {}, 'Site');
  const summary = el('p', { class: 'site-summary' });
  const canvas = el('canvas', { id: 'site-canvas', style: 'width:100%;max-width:900px', role: 'img', 'aria-label': 'The site: walls, floor, victims, start poses and the drone’s coverage path' });
  const legend = el(
    'p',
    { class: 'legend' },
    el('span', { style: 'color:#111' }, '■ wall '),
    el('span', { style: 'color:#77777c' }, '■ unknown '),
    el('span', { style: `color:${COLORS.victim}` }, '● victim '),
    el('span', { style: `color:${COLORS.ugv}` }, '■ UGV start '),
    el('span', { style: `color:${COLORS.uav}` }, '▲ UAV start — coverage path'),
  );
  const seeds = el('input', { type: 'number', min: 1, max: 1000, value: 10, name: 'count' });
  const launch = el('button', { type: 'button', class: 'btn', id: 'site-compare', disabled: true }, 'Compare the teams here');
  const view = el('section', { class: 'card', id: 'site-view', hidden: true }, title, summary, canvas, legend, el('div', { class: 'toolbar' }, field('Seeds', seeds), launch));
  root.append(el('h1', {}, 'Sites'), form, el('section', { class: 'card' }, el('h2', {}, 'Stored sites'), list), view);

  let shown = null;
  async function show(siteName) {
    try {
      const s = await getScenario(siteName);
      if (!isCurrent()) return;
      shown = s;
      view.hidden = false;
      title.textContent = s.name;
      summary.textContent = s.description || '';
      launch.disabled = false;
      window.sarSite = { scenario: s, drawn: drawSite(canvas, s) };
    } catch (e) {
      message.textContent = e.message;
    }
  }

  async function refresh() {
    let all = [];
    try {
      all = await listScenarios();
    } catch (e) {
      message.textContent = e.message;
      return;
    }
    if (!isCurrent()) return;
    const stored = all.filter((s) => !s.builtin);
    list.replaceChildren(
      ...(stored.length
        ? stored.map((s) => el('li', {}, el('a', { href: `#/sites/${encodeURIComponent(s.name)}` }, s.name), ` — ${s.arena_size[0]} × ${s.arena_size[1]} m, ${s.obstacles} obstacles, ${s.victims} victims`))
        : [el('li', {}, 'None yet.')]),
    );
  }

  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    message.textContent = 'Importing…';
    const body = new FormData();
    for (const f of files.files) body.append('file', f, f.name);
    for (const input of [victims, seed, name, wallHeight, cellM]) {
      if (input.value !== '') body.append(input.name, input.value);
    }
    submit.disabled = true;
    try {
      const r = await upload(body);
      message.textContent = `Imported '${r.name}' (${r.format})${r.skipped.length ? `; skipped: ${r.skipped.join(', ')}` : ''}.`;
      await refresh();
      location.hash = `#/sites/${encodeURIComponent(r.name)}`;
    } catch (e) {
      message.textContent = e.field ? `${e.field}: ${e.message}` : e.message;
      message.dataset.field = e.field || '';
    } finally {
      submit.disabled = false;
    }
  });

  launch.addEventListener('click', async () => {
    if (!shown) return;
    launch.disabled = true;
    try {
      // 2 frames/s: a site's occupancy grids are large, and a comparison needs the results,
      // not a smooth replay (the service's per-mission frame budget refuses 10/s on a site).
      const b = await post('/api/batches', { scenario: shown.name, teams: TEAMS, count: Number(seeds.value) || 10, frame_rate_hz: 2 });
      location.hash = `#/compare?batch=${encodeURIComponent(b.id)}`;
    } catch (e) {
      message.textContent = e.field ? `${e.field}: ${e.message}` : e.message;
      launch.disabled = false;
    }
  });

  const onResize = () => shown && drawSite(canvas, shown);
  window.addEventListener('resize', onResize);
  refresh();
  if (arg) show(decodeURIComponent(arg));
  return () => window.removeEventListener('resize', onResize);
}
