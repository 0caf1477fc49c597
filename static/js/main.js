// Hash router of the dashboard: #/launch, #/live/{id}, #/replay/{id}, #/missions, #/compare,
// #/sweeps, #/sweeps/{id}, #/sites, #/sites/{name}, #/report, #/reports/{id}.
// Each page module exports `mount(root, {arg, params})` returning a cleanup function that
// closes its sockets and timers when the user navigates away.

import { parseHash } from './util.js';
import * as launch from './pages/launch.js';
import * as live from './pages/live.js';
import * as replay from './pages/replay.js';
import * as missions from './pages/missions.js';
import * as compare from './pages/compare.js';
import * as sweeps from './pages/sweeps.js';
import * as sites from './pages/sites.js';
import * as reports from './pages/reports.js';

const PAGES = { launch, live, replay, missions, compare, sweeps, sites, report: reports, reports };
const NAV_OF = { launch: 'launch', live: 'missions', replay: 'missions', missions: 'missions', compare: 'compare', sweeps: 'sweeps', sites: 'sites', report: 'report', reports: 'report' };

let cleanup = null;
let generation = 0;

function route() {
  const { page, arg, params } = parseHash(location.hash);
  const name = PAGES[page] ? page : 'launch';
  if (cleanup) {
    try {
      cleanup();
    } catch (e) {
      console.warn('cleanup failed', e);
    }
    cleanup = null;
  }
  generation += 1;
  const root = document.getElementById('main');
  root.replaceChildren();
  document.body.dataset.page = name;
  for (const a of document.querySelectorAll('header nav a')) {
    if (a.dataset.page === NAV_OF[name]) a.setAttribute('aria-current', 'page');
    else a.removeAttribute('aria-current');
  }
  const mine = generation;
  const c = PAGES[name].mount(root, { arg, params, isCurrent: () => mine === generation });
  cleanup = typeof c === 'function' ? c : null;
}

window.addEventListener('hashchange', () => {
  route();
  // Keyboard and screen-reader users land on the new page's content, not on the old link.
  document.getElementById('main').focus({ preventScroll: false });
});
// The skip link moves focus without touching the hash (the hash is the route).
document.querySelector('a.skip').addEventListener('click', (ev) => {
  ev.preventDefault();
  document.getElementById('main').focus();
});
route();
