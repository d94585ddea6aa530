// One machine: link and controller state, position, feed and spindle, overrides, its current
// job (with pause / resume / cancel) and its recent jobs.
import {api} from './api.js';
import {actionButtons} from './queue.js';
import {clock, errorText, h, toast} from './ui.js';
import {stateClass} from './chips.js';

// GRBL's real-time overrides (POST /api/machines/{name}/override) for the job streaming now.
const overrides = [['Feed −10 %', {feed: '-10'}], ['Feed 100 %', {feed: '100'}], ['Feed +10 %', {feed: '+10'}],
                   ['Rapid 25 %', {rapid: 25}], ['Rapid 50 %', {rapid: 50}], ['Rapid 100 %', {rapid: 100}]];

function overrideButtons(name, enabled) {
  return h('div', {class: 'actions overrides', role: 'group', 'aria-label': 'overrides'}, overrides.map(([label, body]) =>
    h('button', {type: 'button', disabled: !enabled, 'data-override': JSON.stringify(body), 'data-focus': `override-${label}`, onclick: async () => {
      try {
        await api(`/api/machines/${encodeURIComponent(name)}/override`, {method: 'POST', json: body});
      } catch (e) { toast(errorText(e), 'error'); }
    }}, label)));
}

const xyz = (p) => (p ? `X ${p.x.toFixed(3)}  Y ${p.y.toFixed(3)}  Z ${p.z.toFixed(3)}` : '–');

export function mount(root, store, name) {
  const body = h('div', {class: 'machine'});
  root.append(body);
  const render = () => {
    const focused = document.activeElement?.dataset?.focus;  // kept across re-renders (keyboard use)
    draw();
    if (focused) body.querySelector(`[data-focus="${focused}"]`)?.focus();
  };
  const draw = () => {
    const m = store.machines.get(name);
    if (!m) return body.replaceChildren(h('h1', {}, name), h('p', {}, 'loading…'));
    const job = m.current_job ? store.jobs.get(m.current_job) : null;
    const ov = m.overrides_percent;
    const recent = [...store.jobs.values()].filter((j) => j.machine === name).sort((a, b) => b.id - a.id).slice(0, 10);
    body.replaceChildren(
      h('h1', {}, name, ' ', h('span', {class: `badge ${stateClass(m.controller_state || m.link)}`}, m.controller_state || m.link || '–')),
      h('dl', {class: 'dro'},
        h('dt', {}, 'link'), h('dd', {}, m.link || '–'),
        h('dt', {}, 'work position'), h('dd', {class: 'mono'}, xyz(m.work_position_mm || m.position_mm)),
        h('dt', {}, 'machine position'), h('dd', {class: 'mono'}, xyz(m.machine_position_mm)),
        h('dt', {}, 'feed'), h('dd', {}, m.feed_mm_per_min !== null && m.feed_mm_per_min !== undefined ? `${m.feed_mm_per_min} mm/min` : '–'),
        h('dt', {}, 'spindle'), h('dd', {}, m.spindle_rpm !== null && m.spindle_rpm !== undefined ? `${m.spindle_rpm} rpm` : '–'),
        h('dt', {}, 'overrides'), h('dd', {'data-testid': 'overrides'}, ov ? `feed ${ov.feed} %, rapid ${ov.rapid} %, spindle ${ov.spindle} %` : '–'),
        h('dt', {}, 'transport'), h('dd', {}, `${m.transport.kind}${m.transport.sim_speedup ? ` (×${m.transport.sim_speedup})` : ''}, ${m.dialect}`),
        m.last_error ? [h('dt', {}, 'last error'), h('dd', {class: 'error'}, m.last_error)] : null),
      m.transport.kind.startsWith('modbus') ? null
        : overrideButtons(name, !!job && ['streaming', 'paused'].includes(job.state)),
      h('section', {'aria-label': 'Current job'}, h('h2', {}, 'Current job'),
        job ? h('div', {}, h('p', {}, h('a', {href: `#/jobs/${job.id}`}, `#${job.id} ${job.name}`), ` ${job.state} ${Math.floor(job.progress_percent || 0)} %`),
                h('div', {class: 'actions'}, actionButtons(job))) : h('p', {}, 'none')),
      h('section', {'aria-label': 'Recent jobs'}, h('h2', {}, 'Recent jobs'),
        h('ul', {}, recent.map((j) => h('li', {}, h('a', {href: `#/jobs/${j.id}`}, `#${j.id} ${j.name}`), ` ${j.state} · ${clock(j.created_at)}`)))));
  };
  if (!store.machines.has(name)) api(`/api/machines/${encodeURIComponent(name)}`).then((m) => { store.machines.set(name, m); render(); }).catch(() => {});
  render();
  let frame = 0;  // machine events come with every progress event while streaming
  return {update() { cancelAnimationFrame(frame); frame = requestAnimationFrame(render); },
          unmount() { cancelAnimationFrame(frame); }};
}
