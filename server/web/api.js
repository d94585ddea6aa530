// bassod's HTTP API (docs/api.md) from the page: same-origin fetches, JSON in and out. The
// session cookie (after login) travels by itself; errors carry the server's {"error": {...}}.

export class ApiError extends Error {
  constructor(status, body) {
    super(body && body.error ? body.error.message : `HTTP ${status}`);
    this.status = status;
    this.error = body && body.error;
  }
}

export async function api(path, {method = 'GET', json, form} = {}) {
  const options = {method, headers: {}, credentials: 'same-origin'};
  if (json !== undefined) {
    options.headers['Content-Type'] = 'application/json';
    options.body = JSON.stringify(json);
  }
  if (form) options.body = form;
  const r = await fetch(path, options);
  if (r.status === 204) return null;
  const body = await r.json().catch(() => null);
  if (!r.ok) {
    if (r.status === 401 && path !== '/api/login') window.dispatchEvent(new CustomEvent('basso:unauthorized'));
    throw new ApiError(r.status, body);
  }
  return body;
}

// A binary resource (the 3D data); null when it is not (yet) made (404).
export async function binary(path) {
  const r = await fetch(path, {credentials: 'same-origin'});
  if (r.status === 404) return null;
  if (!r.ok) throw new ApiError(r.status, await r.json().catch(() => null));
  return r.arrayBuffer();
}

export const jobAction = (id, action, body) => api(`/api/jobs/${id}/${action}`, {method: 'POST', json: body});
export const deleteJob = (id) => api(`/api/jobs/${id}`, {method: 'DELETE'});

// Which actions a job's state allows (docs/api.md, "Actions").
export function allowedActions(job) {
  const s = job.state;
  const live = ['queued', 'generating', 'ready', 'waiting', 'streaming', 'paused'].includes(s);
  const finished = ['done', 'failed', 'cancelled', 'interrupted'].includes(s);
  const out = [];
  if (!job.dry_run && !job.start_requested && ['queued', 'generating', 'ready', 'waiting'].includes(s)) out.push('start');
  if (s === 'streaming') out.push('pause');
  if (s === 'paused') out.push('resume');
  if (live && !(job.dry_run && s === 'ready')) out.push('cancel');
  if (finished) out.push('retry');
  if (finished && job.lines_total > 0 && !job.dry_run) out.push('retry-from');
  if (!['generating', 'streaming', 'paused'].includes(s)) out.push('delete');
  return out;
}
