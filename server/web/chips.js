// The strip of machine chips on every view: name, link and controller state in colour, the
// current job and its percent. A chip opens the machine's view.
import {h} from './ui.js';

export function stateClass(state) {
  const s = (state || '').toLowerCase();
  if (s.startsWith('run') || s === 'streaming') return 'run';
  if (s.startsWith('hold') || s === 'paused') return 'hold';
  if (s.startsWith('alarm') || s === 'error' || s === 'failed') return 'alarm';
  if (s === 'idle' || s === 'connected' || s === 'done') return 'idle';
  return 'unknown';
}

export function renderChips(root, store) {
  const chips = [...store.machines.values()].map((m) => {
    const job = m.current_job ? store.jobs.get(m.current_job) : null;
    const state = m.controller_state || m.link || 'unknown';
    return h('a', {class: `chip ${stateClass(state)}`, href: `#/machines/${encodeURIComponent(m.name)}`,
                   'data-machine': m.name},
             h('span', {class: 'chip-name'}, m.name),
             h('span', {class: 'chip-state'}, `${m.link || 'idle'} · ${m.controller_state || '–'}`),
             job ? h('span', {class: 'chip-job'}, `#${job.id} ${job.name} ${Math.floor(job.progress_percent || 0)} %`) : null);
  });
  root.replaceChildren(...chips);
}
