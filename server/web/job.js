// One job: state, progress and actions; the shaded preview and the interactive 3D view; the
// dry run's carved-stock and error-map images; the report; the program with line numbers and
// "resume from this line"; the state transitions; the files to download.
import {api, jobAction} from './api.js';
import {actionButtons} from './queue.js';
import {between, clock, duration, errorText, h, toast} from './ui.js';
import {createView} from './view3d.js';

// A job has its artifacts once it has a program (and is not being generated again after a retry).
const hasArtifacts = (job) => job.lines_total > 0 && !['queued', 'generating'].includes(job.state);
const finished = ['done', 'failed', 'cancelled', 'interrupted'];
const files = ['preview.png', 'relief.png', 'relief.stl', 'program.nc', 'carved.png', 'error-map.png', 'report.json'];
const PAGE = 400;  // program lines shown at a time

function statusBlock(job) {
  return h('div', {class: 'status'},
    h('p', {}, h('span', {class: `badge ${job.state}`, 'data-testid': 'job-state'}, job.state), ' ',
      job.dry_run ? 'dry run' : `on ${job.machine || '–'}`, job.machine_state ? ` · controller ${job.machine_state}` : ''),
    h('progress', {max: 100, value: job.progress_percent || 0, 'aria-label': 'progress'}),
    h('p', {class: 'meta', 'data-testid': 'job-progress'},
      `${(job.progress_percent || 0).toFixed(1)} % · line ${job.lines_acked || 0} of ${job.lines_total || 0}`,
      ` · planned ${duration(job.estimated_seconds)}`,
      job.state === 'streaming' || job.state === 'paused' ? ` · ETA ${duration(job.eta_seconds)}` : '',
      job.finished_at ? ` · took ${duration(between(job.started_at || job.created_at, job.finished_at))}` : ''),
    job.error ? h('p', {class: 'error'}, `${job.error.code}: ${job.error.message}`) : null,
    h('div', {class: 'actions'}, actionButtons(job)));
}

function reportBlock(report, job) {
  const rt = report.run_time || {}, prog = report.program || {}, dry = report.dry_run || {};
  const rows = [
    ['planned run time', duration(rt.planned_seconds)], ['path length', rt.length_mm ? `${rt.length_mm.toFixed(0)} mm` : '–'],
    ['program', prog.lines ? `${prog.lines} lines, ${prog.bytes} bytes, ${prog.moves} moves` : '–'],
    ['relief', report.relief ? `${report.relief.width_mm?.toFixed?.(1) ?? '?'} × ${report.relief.height_mm?.toFixed?.(1) ?? '?'} mm` : '–'],
    ['dry run', dry.removed_volume_mm3 !== undefined ? `${dry.removed_volume_mm3.toFixed(0)} mm³ removed` : (dry.target ? 'compared with the relief' : '–')],
    ['stages', Object.entries(job.stage_timings || {}).map(([k, v]) => `${k} ${v.toFixed(2)} s`).join(', ') || '–'],
  ];
  return h('section', {class: 'report', 'aria-label': 'Report'}, h('h2', {}, 'Report'),
    h('dl', {}, rows.flatMap(([k, v]) => [h('dt', {}, k), h('dd', {}, v)])),
    (job.warnings || []).length ? h('ul', {class: 'warnings'}, job.warnings.map((w) => h('li', {}, w))) : null);
}

export function mount(root, store, id, params) {
  let job = store.jobs.get(id);
  let view = null, programLines = null, page = 0, selected = Number(params.get('line')) || 0, loaded3d = false;
  const head = h('div', {class: 'job-head'});
  const status = h('div', {});
  const viewBox = h('div', {class: 'view3d-box'});
  const modeSel = h('select', {'aria-label': '3D view shows'}, h('option', {value: 'relief'}, 'relief (target)'),
                    h('option', {value: 'part'}, 'part cut so far'), h('option', {value: 'carved'}, 'dry run result'));
  const exag = h('input', {type: 'range', min: 1, max: 10, step: 1, value: 2, 'aria-label': 'height exaggeration'});
  const threeD = h('section', {class: 'three', 'aria-label': '3D view'}, h('h2', {}, '3D view'),
    h('div', {class: 'toolbar'}, h('label', {}, 'Show ', modeSel), h('label', {}, 'Z × ', exag),
      h('button', {type: 'button', onclick: () => view && view.resetView()}, 'Reset view')), viewBox,
    h('p', {class: 'legend'}, h('span', {class: 'sw cut'}), 'cut ', h('span', {class: 'sw todo'}), 'to cut ',
      h('span', {class: 'sw rapid'}), 'rapid ', h('span', {class: 'sw tool'}), 'tool at the last acknowledged line'));
  const images = h('section', {class: 'images', 'aria-label': 'Pictures'});
  const report = h('div', {});
  const program = h('section', {class: 'program', 'aria-label': 'Program'});
  const transitions = h('section', {class: 'transitions', 'aria-label': 'Transitions'});
  const downloads = h('section', {class: 'downloads', 'aria-label': 'Files'}, h('h2', {}, 'Files'),
    h('ul', {}, files.map((f) => h('li', {}, h('a', {href: `/api/jobs/${id}/files/${f}`, download: `job${id}-${f}`}, f)))));
  root.append(head, status, h('div', {class: 'job-grid'}, threeD, images), report, program, transitions, downloads);

  modeSel.addEventListener('change', () => view && view.setMode(modeSel.value));
  exag.addEventListener('input', () => view && view.setExaggeration(Number(exag.value)));

  function renderProgram() {
    if (!programLines) return;
    const canResume = finished.includes(job.state) && !job.dry_run;
    const start = page * PAGE, end = Math.min(programLines.length, start + PAGE);
    const list = h('ol', {class: 'gcode', start: start + 1}, programLines.slice(start, end).map((text, k) => {
      const n = start + k + 1;
      return h('li', {class: [n === selected ? 'selected' : '', n <= (job.last_acked_line || 0) ? 'acked' : ''].join(' ')},
        h('button', {type: 'button', class: 'ln', 'aria-label': `select line ${n}`, onclick: () => { selected = n; renderProgram(); }}, String(n)),
        h('code', {}, text));
    }));
    const goto = h('input', {type: 'number', min: 1, max: programLines.length, value: selected || start + 1, 'aria-label': 'line'});
    program.replaceChildren(h('h2', {}, `Program (${programLines.length} lines)`),
      h('div', {class: 'toolbar'},
        h('button', {type: 'button', disabled: page === 0, onclick: () => { page--; renderProgram(); }}, '◀ earlier'),
        h('span', {}, ` lines ${start + 1}–${end} `),
        h('button', {type: 'button', disabled: end >= programLines.length, onclick: () => { page++; renderProgram(); }}, 'later ▶'),
        h('label', {}, ' go to line ', goto),
        h('button', {type: 'button', onclick: () => { selected = Number(goto.value); page = Math.floor((selected - 1) / PAGE); renderProgram(); }}, 'Go'),
        canResume && selected > 0
          ? h('button', {type: 'button', class: 'primary', 'data-action': 'resume-from', onclick: async () => {
              try {
                await jobAction(id, 'retry', {from_line: selected});
                toast(`job #${id} will resume from line ${selected}: start it when the stock is ready`);
              } catch (e) { toast(errorText(e), 'error'); }
            }}, `Resume from line ${selected}`)
          : null),
      list);
  }

  async function loadArtifacts() {
    if (!job || !hasArtifacts(job)) return;
    const gcode = job.input_kind === 'gcode';
    images.replaceChildren(h('h2', {}, 'Pictures'), ...(gcode ? [h('p', {}, 'A G-code job has no relief pictures.')]
      : [['preview.png', 'shaded relief'], ['carved.png', 'dry run: carved stock'], ['error-map.png', 'dry run: error map']].map(([f, label]) =>
          h('figure', {}, h('img', {src: `/api/jobs/${id}/files/${f}`, alt: label}), h('figcaption', {}, label)))));
    if (!loaded3d) {
      loaded3d = true;
      view = createView(viewBox);
      const got = await view.load(id, {relief: !gcode});
      viewBox.dataset.loaded = JSON.stringify(got);
      if (['streaming', 'paused', 'done', 'interrupted', 'failed', 'cancelled'].includes(job.state) && got.carved) modeSel.value = 'part';
      view.setMode(modeSel.value);
      view.setCutLine(job.last_acked_line || 0);
    }
    try {
      report.replaceChildren(reportBlock(await api(`/api/jobs/${id}/files/report.json`), job));
    } catch (e) { report.replaceChildren(h('p', {class: 'error'}, errorText(e))); }
    if (!programLines) {
      const r = await fetch(`/api/jobs/${id}/files/program.nc`, {credentials: 'same-origin'});
      if (r.ok) {
        programLines = (await r.text()).replace(/\n$/, '').split('\n');
        if (selected) page = Math.floor((selected - 1) / PAGE);
        renderProgram();
      }
    }
  }

  async function loadTransitions() {
    const t = await api(`/api/jobs/${id}/transitions`);
    transitions.replaceChildren(h('h2', {}, 'Transitions'), h('table', {},
      h('thead', {}, h('tr', {}, h('th', {}, 'at'), h('th', {}, 'from'), h('th', {}, 'to'), h('th', {}, 'reason'))),
      h('tbody', {}, t.transitions.map((x) => h('tr', {}, h('td', {}, clock(new Date(x.at_ms).toISOString())),
        h('td', {}, x.from || '–'), h('td', {}, x.to), h('td', {}, x.reason))))));
  }

  function render() {
    if (!job) {
      head.replaceChildren(h('h1', {}, `Job #${id}`));
      status.replaceChildren(h('p', {}, 'loading…'));
      return;
    }
    head.replaceChildren(h('h1', {}, `#${job.id} ${job.name}`), h('p', {class: 'meta'}, `created ${clock(job.created_at)}`));
    status.replaceChildren(statusBlock(job));
    if (view) view.setCutLine(job.last_acked_line || 0);
  }

  let lastState = null;
  async function refresh() {
    job = store.jobs.get(id) || job;
    render();
    if (!job || job.state === lastState) return;
    lastState = job.state;
    try {
      await Promise.all([loadArtifacts(), loadTransitions()]);
      renderProgram();
    } catch (e) { toast(errorText(e), 'error'); }
  }
  if (!job) api(`/api/jobs/${id}`).then((j) => { store.jobs.set(id, j); refresh(); }).catch((e) => {
    head.replaceChildren(h('h1', {}, `Job #${id}`));
    status.replaceChildren(h('p', {class: 'error'}, errorText(e)));
  });
  refresh();
  return {
    update(what) { if (what.all || what.job === id) refresh(); },
    unmount() { if (view) view.dispose(); },
  };
}
