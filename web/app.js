// The tablet page: signs in with a token kept on the device, shows a layer of the chosen site for
// a day and hour of the week, and asks when and where to clean. Plain browser JavaScript.
'use strict';

const $ = (id) => document.getElementById(id);
const api = '/api/v1';
let token = localStorage.getItem('cleanmap.token') || '';
let heatmapUrl = null;

function showMessage(text) {
  $('message').textContent = text;
  $('message').hidden = !text;
}

async function call(path) {
  const response = await fetch(api + path, { headers: { Authorization: 'Bearer ' + token } });
  if (!response.ok) {
    let detail = response.statusText;
    try { detail = (await response.json()).detail || detail; } catch (e) { /* not JSON */ }
    const error = new Error(detail);
    error.status = response.status;
    throw error;
  }
  return response;
}

function slotLabel() {
  return $('day').value + '-' + String($('hour').value).padStart(2, '0');
}

async function refreshHeatmap() {
  const site = $('site').value;
  if (!site) return;
  $('hour-label').textContent = String($('hour').value).padStart(2, '0') + ':00';
  const query = `?slot=${slotLabel()}&scale=4`;
  try {
    const image = await call(`/sites/${site}/heatmaps/${$('layer').value}.png${query}`);
    const meta = await (await call(`/sites/${site}/heatmaps/${$('layer').value}.json${query}`)).json();
    if (heatmapUrl) URL.revokeObjectURL(heatmapUrl);
    heatmapUrl = URL.createObjectURL(await image.blob());
    $('heatmap').src = heatmapUrl;
    $('legend-min').textContent = Number(meta.value_min).toPrecision(2);
    $('legend-max').textContent = Number(meta.value_max).toPrecision(2);
    $('legend-unit').textContent = meta.unit;
    $('map-info').textContent = `${meta.slot}: ${meta.known_cells} cells observed, ` +
      `${meta.width} x ${meta.height} cells of ${meta.cell_size} m from (${meta.origin.x}, ${meta.origin.y}) m`;
    showMessage('');
  } catch (e) {
    showMessage(e.status === 401 ? 'The server does not accept this token: sign in again.' : e.message);
  }
}

async function loadSite() {
  const zones = (await (await call(`/sites/${$('site').value}/zones`)).json()).zones;
  $('zone').replaceChildren(...zones.map((z) => new Option(z.name, z.name)));
  await refreshHeatmap();
}

async function signIn() {
  try {
    const sites = (await (await call('/sites')).json()).sites;
    $('site').replaceChildren(...sites.map((s) => new Option(s.name, s.id)));
    $('app').hidden = false;
    $('signout').hidden = false;
    showMessage(sites.length ? '' : 'No sites yet.');
    if (sites.length) await loadSite();
  } catch (e) {
    $('app').hidden = true;
    showMessage(e.status === 401 || e.status === 403 ? 'Sign-in failed: ' + e.message : e.message);
  }
}

$('signin').addEventListener('submit', (event) => {
  event.preventDefault();
  token = $('token').value.trim();
  localStorage.setItem('cleanmap.token', token);
  signIn();
});
$('signout').addEventListener('click', () => {
  localStorage.removeItem('cleanmap.token');
  token = '';
  $('app').hidden = true;
  $('signout').hidden = true;
});
$('site').addEventListener('change', loadSite);
for (const id of ['layer', 'day', 'hour']) $(id).addEventListener('change', refreshHeatmap);
$('hour').addEventListener('input', () => {
  $('hour-label').textContent = String($('hour').value).padStart(2, '0') + ':00';
});
$('now').addEventListener('click', async () => {
  const meta = await (await call(`/sites/${$('site').value}/heatmaps/${$('layer').value}.json?slot=now`)).json();
  const [day, hour] = meta.slot.split('-');
  $('day').value = day;
  $('hour').value = Number(hour.slice(0, 2));
  refreshHeatmap();
});

$('when').addEventListener('submit', async (event) => {
  event.preventDefault();
  try {
    const zone = encodeURIComponent($('zone').value);
    const answer = await (await call(`/sites/${$('site').value}/when-to-clean?zone=${zone}` +
      `&duration=${$('duration').value}&limit=5`)).json();
    $('when-answer').replaceChildren(...answer.candidates.map((c) => {
      const li = document.createElement('li');
      const start = new Date(c.start).toLocaleString([], { weekday: 'short', hour: '2-digit', minute: '2-digit' });
      li.innerHTML = `<strong>${start}</strong> &ndash; ${c.expected_people.toFixed(2)} people expected` +
        `<br><span class="muted">${c.has_data ? Math.round(c.confidence * 100) + '% confidence' : 'no observations at this time: estimate from other hours'}</span>`;
      return li;
    }));
  } catch (e) { showMessage(e.message); }
});
$('where').addEventListener('click', async () => {
  try {
    const answer = await (await call(`/sites/${$('site').value}/where-to-clean`)).json();
    $('where-answer').replaceChildren(...answer.zones.map((z) => {
      const li = document.createElement('li');
      li.innerHTML = `<strong>${z.zone}</strong><br><span class="muted">${z.reason}</span>`;
      return li;
    }));
  } catch (e) { showMessage(e.message); }
});

if (token) {
  $('token').value = token;
  signIn();
}
