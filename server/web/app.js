// The page's shell: the store of jobs and machines kept live from /api/events, the hash router
// (#/ queue, #/new, #/jobs/ID, #/machines/NAME, #/login), the machine chips and the Stop /
// Hold / Resume strip shown while anything moves.
import {api, jobAction} from './api.js';
import {renderChips} from './chips.js';
import {connect, disconnect} from './live.js';
import {toast, errorText} from './ui.js';
import * as queueView from './queue.js';
import * as newJobView from './newjob.js';
import * as jobView from './job.js';
import * as machineView from './machine.js';
import * as loginView from './login.js';

export const store = {
  jobs: new Map(),      // id → job (GET /api/jobs/{id} shape)
  machines: new Map(),  // name → machine (GET /api/machines/{name} shape)
  listeners: new Set(),
  changed(what) {
    for (const f of this.listeners) f(what);
  },
};

const live = document.getElementById('live');
let view = null;  // {update(what), unmount()}
let needsLogin = false;

async function refetch() {
  const [jobs, machines] = await Promise.all([api('/api/jobs?limit=200'), api('/api/machines')]);
  store.jobs = new Map(jobs.jobs.map((j) => [j.id, j]));
  store.machines = new Map(machines.machines.map((m) => [m.name, m]));
  store.changed({all: true});
}

async function refreshJob(id) {
  try {
    store.jobs.set(id, await api(`/api/jobs/${id}`));
  } catch (e) {
    if (e.status === 404) store.jobs.delete(id);
  }
  store.changed({job: id});
}

function onEvent(type, data) {
  if (type === 'machine') {
    store.machines.set(data.name, {...store.machines.get(data.name), ...data});
    store.changed({machine: data.name});
  } else if (type === 'progress') {
    const j = store.jobs.get(data.id);
    if (!j) return refreshJob(data.id);
    Object.assign(j, data);
    store.changed({job: data.id, progress: true});
  } else if (data.state === 'deleted') {
    store.jobs.delete(data.id);
    store.changed({job: data.id});
  } else {
    refreshJob(data.id);  // a transition: the full job (timings, warnings, ETA) from the API
  }
}

function setLive(state) {
  live.textContent = state === 'live' ? 'live' : state === 'reconnecting' ? 'reconnecting…' : 'offline';
  live.dataset.state = state;
}

function startLive() {
  connect({
    onOpen: () => refetch().catch((e) => toast(errorText(e), 'error')),
    onEvent,
    onState: setLive,
  });
}

// --- motion controls shown while anything moves ---------------------------------------------
function moving(states) {
  return [...store.jobs.values()].filter((j) => states.includes(j.state));
}
async function actOn(jobs, action) {
  const results = await Promise.allSettled(jobs.map((j) => jobAction(j.id, action)));
  for (const r of results) if (r.status === 'rejected') toast(errorText(r.reason), 'error');
}
function renderControls() {
  const controls = document.getElementById('controls');
  const streaming = moving(['streaming']), paused = moving(['paused']);
  controls.hidden = streaming.length + paused.length === 0;
  document.getElementById('hold').disabled = streaming.length === 0;
  document.getElementById('resume').disabled = paused.length === 0;
}
document.getElementById('stop').addEventListener('click', () => actOn(moving(['streaming', 'paused']), 'cancel'));
document.getElementById('hold').addEventListener('click', () => actOn(moving(['streaming']), 'pause'));
document.getElementById('resume').addEventListener('click', () => actOn(moving(['paused']), 'resume'));

// --- router -------------------------------------------------------------------------------
function route() {
  const hash = location.hash || '#/';
  const root = document.getElementById('view');
  if (view) view.unmount();
  root.replaceChildren();
  const [, first, second] = hash.split('?')[0].split('/');
  const params = new URLSearchParams(hash.split('?')[1] || '');
  if (needsLogin) view = loginView.mount(root, {onLogin: loggedIn});
  else if (first === 'new') view = newJobView.mount(root, store);
  else if (first === 'jobs' && second) view = jobView.mount(root, store, Number(second), params);
  else if (first === 'machines' && second) view = machineView.mount(root, store, decodeURIComponent(second));
  else view = queueView.mount(root, store);
  for (const a of document.querySelectorAll('[data-nav]'))
    a.setAttribute('aria-current', a.dataset.nav === (first === 'new' ? 'new' : first ? '' : 'queue') ? 'page' : 'false');
  document.body.dataset.view = needsLogin ? 'login' : first || 'queue';
}

function loggedIn() {
  needsLogin = false;
  disconnect();
  startLive();
  route();
}

let frame = 0;
store.listeners.add((what) => {
  cancelAnimationFrame(frame);
  frame = requestAnimationFrame(() => {
    renderChips(document.getElementById('chips'), store);
    renderControls();
  });
  if (view) view.update(what);
});

window.addEventListener('hashchange', route);
window.addEventListener('basso:unauthorized', () => {
  if (needsLogin) return;
  needsLogin = true;
  disconnect();
  setLive('offline');
  route();
});

async function main() {
  const session = await api('/api/session');
  needsLogin = session.auth_required && !session.authenticated;
  route();
  if (!needsLogin) startLive();
  else setLive('offline');
}
main().catch((e) => toast(errorText(e), 'error'));
