// The queue: to do / running / finished columns of job cards. A card shows the shaded preview,
// name, machine, planned run time, ETA while streaming, and only the actions its state allows.
// The finished column is the history, newest first, with durations.
import {allowedActions, deleteJob, jobAction} from './api.js';
import {between, duration, errorText, h, toast} from './ui.js';

const columns = [
  {key: 'todo', title: 'To do', states: ['queued', 'generating', 'ready', 'waiting']},
  {key: 'running', title: 'Running', states: ['streaming', 'paused']},
  {key: 'finished', title: 'Finished', states: ['done', 'failed', 'cancelled', 'interrupted']},
];

function column(job) {
  if (job.dry_run && job.state === 'ready') return 'finished';  // a dry run ends at ready
  return columns.find((c) => c.states.includes(job.state))?.key || 'todo';
}

export function thumbnail(job) {
  // A job with a program has its relief pictures (they are written before program.nc).
  if (job.input_kind === 'gcode' || !(job.lines_total > 0) || ['queued', 'generating'].includes(job.state))
    return h('div', {class: 'thumb empty', 'aria-hidden': 'true'}, job.input_kind === 'gcode' ? 'G-code' : '…');
  return h('img', {class: 'thumb', src: `/api/jobs/${job.id}/files/preview.png?v=${encodeURIComponent(job.updated_at || '')}`,
                   alt: `preview of ${job.name}`, loading: 'lazy'});
}

const labels = {start: 'Start', pause: 'Pause', resume: 'Resume', cancel: 'Cancel', retry: 'Retry',
                'retry-from': 'Retry from line…', delete: 'Delete'};

export function actionButtons(job) {
  return allowedActions(job).map((a) => h('button', {
    type: 'button', class: `act act-${a}`, 'data-action': a, 'data-focus': `${job.id}-${a}`,
    onclick: async () => {
      if (a === 'retry-from') return (location.hash = `#/jobs/${job.id}?line=${(job.last_acked_line || 0) + 1}`);
      try {
        if (a === 'delete') await deleteJob(job.id);
        else await jobAction(job.id, a);
      } catch (e) {
        toast(errorText(e), 'error');
      }
    }}, labels[a]));
}

function card(job) {
  const running = job.state === 'streaming' || job.state === 'paused';
  const took = between(job.started_at || job.created_at, job.finished_at);
  return h('article', {class: `card state-${job.state}`, 'data-job': job.id, 'data-state': job.state},
    thumbnail(job),
    h('div', {class: 'card-body'},
      h('h3', {}, h('a', {href: `#/jobs/${job.id}`, 'data-focus': `${job.id}-open`}, `#${job.id} ${job.name}`)),
      h('p', {class: 'meta'},
        h('span', {class: `badge ${job.state}`}, job.dry_run && job.state === 'ready' ? 'dry run ready' : job.state),
        ' ', job.machine || 'no machine'),
      h('p', {class: 'meta'}, `planned ${duration(job.estimated_seconds)}`,
        running ? ` · ETA ${duration(job.eta_seconds)}` : '',
        column(job) === 'finished' && took !== null ? ` · took ${duration(took)}` : ''),
      running || job.state === 'done'
        ? h('progress', {max: 100, value: job.progress_percent || 0, 'aria-label': `progress of ${job.name}`})
        : null,
      job.error ? h('p', {class: 'error'}, job.error.message) : null,
      h('div', {class: 'actions'}, actionButtons(job))));
}

export function mount(root, store) {
  const board = h('div', {class: 'board'});
  root.append(h('h1', {class: 'visually-hidden'}, 'Queue'), board);
  const render = () => {
    const focused = document.activeElement?.dataset?.focus;
    const jobs = [...store.jobs.values()].sort((a, b) => b.id - a.id);
    board.replaceChildren(...columns.map((c) => {
      const mine = jobs.filter((j) => column(j) === c.key);
      if (c.key === 'todo') mine.reverse();  // oldest first: the order they run in
      return h('section', {class: `column col-${c.key}`, 'aria-label': c.title},
               h('h2', {}, `${c.title} (${mine.length})`),
               mine.length ? mine.map(card) : h('p', {class: 'empty-note'}, 'nothing here'));
    }));
    if (focused) board.querySelector(`[data-focus="${focused}"]`)?.focus();
  };
  render();
  let frame = 0;  // progress events come at up to 4 Hz per job: one render per animation frame
  return {update() { cancelAnimationFrame(frame); frame = requestAnimationFrame(render); },
          unmount() { cancelAnimationFrame(frame); }};
}
