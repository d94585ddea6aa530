// New job: drop a picture, depth map, 3D model (STL, OBJ, PLY, OFF) or G-code file; pick a machine
// and a preset (plaque, sign, coin); the common fields (for a model also the relief kind, the view
// and the up direction: the daemon's mesh_relief keys, docs/api.md); the raw job spec
// (docs/job-spec.md) under "Advanced". The server validates the spec: its field-path errors are
// shown next to the field they name.
import {api} from './api.js';
import {errorText, h, toast} from './ui.js';

let presets = null;
async function loadPresets() {
  if (!presets) presets = (await (await fetch('/web/presets.json')).json()).presets;
  return presets;
}

function field(id, label, input, hint) {
  input.id = id;
  input.setAttribute('aria-describedby', `err-${id}`);
  return h('div', {class: 'field'}, h('label', {for: id}, label), input,
           hint ? h('small', {}, hint) : null,
           h('p', {class: 'field-error', id: `err-${id}`, 'data-error-for': id, 'aria-live': 'polite'}));
}

export function mount(root, store) {
  const file = h('input', {type: 'file', name: 'file', required: true,
                           accept: 'image/*,.nc,.gcode,.ngc,.tap,.stl,.obj,.ply,.off'});
  const drop = h('div', {class: 'drop', tabindex: 0, role: 'button', 'aria-label': 'choose or drop a file'},
                 h('strong', {}, 'Drop a picture, depth map, 3D model or G-code file here'),
                 h('span', {}, ' or choose one: '), file);
  const kind = h('select', {}, h('option', {value: 'image'}, 'picture (bas relief)'),
                 h('option', {value: 'heightmap'}, 'depth map (bright = near)'),
                 h('option', {value: 'mesh'}, '3D model (STL, OBJ, PLY, OFF)'), h('option', {value: 'gcode'}, 'G-code'));
  // Mesh jobs only (mesh_relief): the view points from the model to the viewer; bas relief
  // (SF 0.02) or high relief (SF 0.6: empty depth = SF × the model's depth along the view), or a
  // sunken relief below the stock top: engraved lines or smooth (depth = the deepest cut).
  const meshKind = h('select', {}, h('option', {value: 'bas'}, 'bas relief'), h('option', {value: 'high'}, 'high relief'),
                     h('option', {value: 'sunken-lines'}, 'sunken: engraved lines'),
                     h('option', {value: 'sunken'}, 'sunken: smooth'));
  const view = h('input', {type: 'text', list: 'views', value: '+z', placeholder: '+z, -x, … or AZ,EL'});
  const up = h('input', {type: 'text', list: 'views', placeholder: 'automatic'});
  const views = h('datalist', {id: 'views'}, ['+z', '-z', '+x', '-x', '+y', '-y', '0,45'].map((v) => h('option', {value: v})));
  const meshFields = h('div', {class: 'grid mesh-only', hidden: true},
    field('mesh-kind', 'Relief kind', meshKind), field('mesh-view', 'View from', view, 'from the model toward the viewer: +z looks down'),
    field('mesh-up', 'Up', up, 'image up; empty: +y, or +z for side views'));
  const machine = h('select', {}, h('option', {value: ''}, '— none (dry run only) —'),
                    [...store.machines.keys()].map((m) => h('option', {value: m}, m)));
  const preset = h('select', {});
  const name = h('input', {type: 'text', placeholder: 'from the file name', maxlength: 120});
  const width = h('input', {type: 'number', step: 'any', min: 1});
  const depth = h('input', {type: 'number', step: 'any', min: 0.1});
  const tool = h('input', {type: 'text', list: 'tools'});
  const tools = h('datalist', {id: 'tools'}, ['flat6', 'flat6.35', 'flat3.175', 'ball3.175', 'ball3', 'ball6', 'bull6r1',
                                              'taper1-10', 'vbit60', 'vbit90'].map((t) => h('option', {value: t})));
  const stepover = h('input', {type: 'number', step: 'any', min: 0.01});
  const dryRun = h('input', {type: 'checkbox'});
  const specText = h('textarea', {rows: 14, spellcheck: 'false', class: 'mono'});
  const advanced = h('details', {class: 'advanced'}, h('summary', {}, 'Advanced: the job spec (JSON)'),
                     field('spec', 'Job spec sent to the server', specText, 'Edit freely: once edited it is sent as it is.'),
                     h('button', {type: 'button', onclick: () => { edited = false; regenerate(); }}, 'Rebuild from the fields'));
  const formError = h('p', {class: 'form-error', role: 'alert'});
  const submit = h('button', {type: 'submit', class: 'primary'}, 'Submit job');
  const form = h('form', {class: 'newjob', novalidate: true},
    h('h1', {}, 'New job'), drop,
    h('div', {class: 'grid'},
      field('kind', 'Input', kind), field('machine', 'Machine', machine), field('preset', 'Preset', preset),
      field('name', 'Name', name), field('width', 'Width (mm)', width), field('depth', 'Relief depth (mm)', depth),
      field('tool', 'Finishing tool', tool), field('stepover', 'Stepover (mm)', stepover),
      h('div', {class: 'field check'}, h('label', {}, dryRun, ' Dry run only (generate and simulate, never stream)'))),
    meshFields, tools, views, advanced, formError, submit);
  root.append(form);

  let edited = false;
  specText.addEventListener('input', () => (edited = true));
  const currentPreset = () => presets.find((p) => p.id === preset.value) || presets[0];
  const lastOp = () => currentPreset().spec.operations.length - 1;
  function buildSpec() {
    if (kind.value === 'gcode') return {};
    const spec = structuredClone(currentPreset().spec);
    if (kind.value === 'mesh') {
      const {pitch_mm} = spec.bas_relief || {};
      delete spec.bas_relief;
      spec.mesh_relief = {kind: meshKind.value, view: view.value.trim(), width_mm: Number(width.value)};
      if (pitch_mm) spec.mesh_relief.pitch_mm = pitch_mm;
      if (depth.value !== '') spec.mesh_relief.depth_mm = Number(depth.value);
      if (up.value.trim()) spec.mesh_relief.up = up.value.trim();
    } else {
      spec.bas_relief = {...spec.bas_relief, width_mm: Number(width.value), depth_mm: Number(depth.value)};
    }
    const op = spec.operations[lastOp()];
    op.tool = tool.value;
    op.stepover_mm = Number(stepover.value);
    return spec;
  }
  function regenerate() {
    if (!edited) specText.value = JSON.stringify(buildSpec(), null, 2);
  }
  function applyPreset() {
    const f = currentPreset().fields;
    width.value = f.width_mm; depth.value = f.depth_mm; tool.value = f.tool; stepover.value = f.stepover_mm;
    regenerate();
  }
  function showKind() {
    meshFields.hidden = kind.value !== 'mesh';
    regenerate();
  }
  for (const el of [width, depth, tool, stepover, view, up]) el.addEventListener('input', regenerate);
  kind.addEventListener('change', showKind);
  meshKind.addEventListener('change', () => {
    depth.value = meshKind.value === 'high' ? '' : currentPreset().fields.depth_mm;
    regenerate();
  });
  preset.addEventListener('change', applyPreset);
  machine.addEventListener('change', () => { if (!machine.value) dryRun.checked = true; });
  dryRun.checked = machine.options.length === 1;
  file.addEventListener('change', () => chose(file.files[0]));
  function chose(f) {
    if (!f) return;
    drop.querySelector('strong').textContent = f.name;
    if (/\.(nc|gcode|ngc|tap)$/i.test(f.name)) kind.value = 'gcode';
    else if (/\.(stl|obj|ply|off)$/i.test(f.name)) kind.value = 'mesh';
    else if (kind.value === 'gcode' || kind.value === 'mesh') kind.value = 'image';
    showKind();
  }
  drop.addEventListener('dragover', (e) => { e.preventDefault(); drop.classList.add('over'); });
  drop.addEventListener('dragleave', () => drop.classList.remove('over'));
  drop.addEventListener('drop', (e) => {
    e.preventDefault();
    drop.classList.remove('over');
    if (e.dataTransfer.files.length) {
      file.files = e.dataTransfer.files;
      chose(file.files[0]);
    }
  });
  drop.addEventListener('keydown', (e) => { if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); file.click(); } });

  // A server field path → the input it belongs to (else the raw spec).
  function inputFor(path) {
    const last = lastOp();
    const map = {'bas_relief.width_mm': 'width', 'bas_relief.depth_mm': 'depth', 'mesh_relief.width_mm': 'width',
                 'mesh_relief.depth_mm': 'depth', 'mesh_relief.kind': 'mesh-kind', 'mesh_relief.view': 'mesh-view',
                 'mesh_relief.up': 'mesh-up', [`operations[${last}].tool`]: 'tool',
                 [`operations[${last}].stepover_mm`]: 'stepover', machine: 'machine', name: 'name', file: 'file',
                 input_kind: 'kind'};
    if (edited || !map[path]) return path === 'file' ? null : 'spec';
    return map[path];
  }
  function clearErrors() {
    formError.textContent = '';
    for (const p of form.querySelectorAll('.field-error')) p.textContent = '';
    for (const i of form.querySelectorAll('[aria-invalid]')) i.removeAttribute('aria-invalid');
  }
  // The server's problems: one {field, message}, or a spec's list ("job spec: 2 problems\n  path message").
  function problems(e) {
    if (e.field) return [{field: e.field, message: e.message}];
    const out = [];
    for (const line of (e.message || '').split('\n').slice(1)) {
      const m = /^\s+([A-Za-z_][\w]*(?:\[\d+\])?(?:\.[A-Za-z_][\w]*(?:\[\d+\])?)*)\s+(.*)$/.exec(line);
      if (m) out.push({field: m[1], message: m[2]});
    }
    return out;
  }
  function showError(err) {
    const e = err.error || {message: String(err.message || err)};
    formError.textContent = errorText(err);
    let first = null;
    for (const p of problems(e)) {
      const id = inputFor(p.field);
      if (!id) continue;
      if (id === 'spec') advanced.open = true;
      const box = form.querySelector(`[data-error-for="${id}"]`);
      box.textContent = (box.textContent ? box.textContent + '; ' : '') + `${p.field}: ${p.message}`;
      document.getElementById(id).setAttribute('aria-invalid', 'true');
      first = first || id;
    }
    if (first) document.getElementById(first).focus();
  }

  form.addEventListener('submit', async (ev) => {
    ev.preventDefault();
    clearErrors();
    if (!file.files[0]) return showError({error: {field: 'file', message: 'choose a file first'}});
    let spec;
    try {
      spec = JSON.parse(specText.value);
    } catch (e) {
      advanced.open = true;
      return showError({error: {field: 'spec', message: `not JSON: ${e.message}`}});
    }
    const data = new FormData();
    data.append('file', file.files[0]);
    data.append('spec', new Blob([JSON.stringify(spec)], {type: 'application/json'}), 'spec.json');
    if (machine.value) data.append('machine', machine.value);
    if (name.value.trim()) data.append('name', name.value.trim());
    if (dryRun.checked) data.append('dry_run', 'true');
    if (kind.value !== 'image') data.append('input_kind', kind.value);
    submit.disabled = true;
    try {
      const job = await api('/api/jobs', {method: 'POST', form: data});
      toast(`job #${job.id} queued`);
      location.hash = '#/';
    } catch (e) {
      showError(e);
    } finally {
      submit.disabled = false;
    }
  });

  loadPresets().then((list) => {
    preset.replaceChildren(...list.map((p) => h('option', {value: p.id}, p.title)));
    applyPreset();
  }).catch((e) => toast(errorText(e), 'error'));
  return {
    update(what) {
      if (what.all || what.machine) {
        const have = new Set([...machine.options].map((o) => o.value));
        for (const m of store.machines.keys()) if (!have.has(m)) machine.append(h('option', {value: m}, m));
      }
    },
    unmount() {},
  };
}
