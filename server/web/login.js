// The login asked for when bassod has an API token: the token is traded for an HttpOnly,
// SameSite=Strict session cookie (POST /api/login); the page never stores the token.
import {api} from './api.js';
import {errorText, h} from './ui.js';

export function mount(root, {onLogin}) {
  const token = h('input', {type: 'password', id: 'token', autocomplete: 'current-password', required: true,
                            'aria-describedby': 'err-token'});
  const err = h('p', {class: 'field-error', id: 'err-token', role: 'alert'});
  const form = h('form', {class: 'login'}, h('h1', {}, 'Log in'),
    h('p', {}, 'This bassod needs its API token (api_token in its config, or BASSO_API_TOKEN).'),
    h('div', {class: 'field'}, h('label', {for: 'token'}, 'API token'), token, err),
    h('button', {type: 'submit', class: 'primary'}, 'Log in'));
  form.addEventListener('submit', async (e) => {
    e.preventDefault();
    err.textContent = '';
    try {
      await api('/api/login', {method: 'POST', json: {token: token.value}});
      onLogin();
    } catch (x) {
      err.textContent = errorText(x);
      token.select();
    }
  });
  root.append(form);
  token.focus();
  return {update() {}, unmount() {}};
}
