// The tablet page: signs in with a token kept on the device, shows a site's static map with the
// people and dirt layers of a day and hour of the week as overlays, lets operators draw zones,
// asks when and where to clean, and opens mission reports. Plain browser JavaScript, no build.
//
// Frame: the SVG works in map metres with y negated (SVG y grows downwards, the map's +y is
// north), so a point (x, y) of the map is drawn at (x, -y). Images from the server are already
// north-up, so they are placed by their south-west origin and size.
'use strict';

const $ = (id) => document.getElementById(id);
const api = '/api/v1';
const svgNs = 'http://www.w3.org/2000/svg';
let token = localStorage.getItem('cleanmap.token') || '';
const objectUrls = {};
let zones = [];
let draft = null;  // {points: [[x, y], ...], name: string|null (editing an existing zone)}
let view = null;  // {x, y, w, h} in SVG units
let extent = null;  // {x0, y0, x1, y1} of everything shown, map metres
let highlighted = new Set();

function showMessage(text) {
  $('message').textContent = text;
  $('message').hidden = !text;
}

// Every call goes through here: the server's problem+json detail becomes the message.
async function call(path, options = {}) {
  const headers = Object.assign({ Authorization: 'Bearer ' + token }, options.headers || {});
  const response = await fetch(api + path, Object.assign({}, options, { headers }));
  if (!response.ok) {
    let detail = response.statusText;
    try { detail = (await response.json()).detail || detail; } catch (e) { /* not JSON */ }
    const error = new Error(detail);
    error.status = response.status;
    throw error;
  }
  return response;
}

function explain(e) {
  if (e.status === 401) return 'The server does not accept this token: sign in again.';
  if (e.status === 403) return 'Not allowed with this token: ' + e.message;
  return e.message;
}

function site() { return encodeURIComponent($('site').value); }

// The site's slots (slot_minutes of its week, from Monday 00:00 local): the label of the slot
// that holds the chosen day and time, spelled as the server spells it (mon-09, or mon-09:30
// where slots are shorter than an hour).
const DAYS = ['mon', 'tue', 'wed', 'thu', 'fri', 'sat', 'sun'];
let slotMinutes = 60;

function two(n) { return String(n).padStart(2, '0'); }

function slotLabel() {
  const minuteOfWeek = DAYS.indexOf($('day').value) * 1440 + Number($('hour').value) * 60 +
    Number($('minute').value || 0);
  const start = Math.floor(minuteOfWeek / slotMinutes) * slotMinutes;
  const day = DAYS[Math.floor(start / 1440) % 7];
  const hour = two(Math.floor((start % 1440) / 60));
  return slotMinutes % 60 === 0 ? `${day}-${hour}` : `${day}-${hour}:${two(start % 60)}`;
}

function timeLabel() { return two($('hour').value) + ':' + two($('minute').value || 0); }

// Minutes to choose from where the site's slots are shorter than an hour.
function useSlotLength(minutes) {
  slotMinutes = minutes > 0 ? minutes : 60;
  const steps = [];
  if (slotMinutes < 60) {
    for (let m = 0; m < 60; m += slotMinutes) steps.push(new Option(two(m), String(m)));
  }
  $('minute').replaceChildren(...(steps.length ? steps : [new Option('00', '0')]));
  $('minute-field').hidden = steps.length === 0;
}

// ---------------------------------------------------------------- map view: pan, zoom, extent

function applyView() {
  if (!view) return;
  $('map').setAttribute('viewBox', `${view.x} ${view.y} ${view.w} ${view.h}`);
  drawScaleBar();
}

// A ruler of a round length (1, 2 or 5 times a power of ten metres) about a fifth of the map
// wide. The SVG keeps its aspect (xMidYMid meet), so metres per pixel is the larger ratio.
function drawScaleBar() {
  const box = $('map').getBoundingClientRect();
  if (!view || box.width === 0) return;
  const metresPerPixel = Math.max(view.w / box.width, view.h / box.height);
  const target = metresPerPixel * box.width / 5;
  const power = Math.pow(10, Math.floor(Math.log10(target)));
  const length = [5, 2, 1].map((k) => k * power).find((l) => l <= target) || power;
  $('scale-bar').querySelector('.ruler').style.width = `${length / metresPerPixel}px`;
  $('scale-bar').querySelector('.length').textContent =
    length >= 1 ? `${length} m` : `${Math.round(length * 100)} cm`;
  $('scale-bar').dataset.metres = String(length);
}

function grow(x0, y0, x1, y1) {
  if (!extent) extent = { x0, y0, x1, y1 };
  extent = { x0: Math.min(extent.x0, x0), y0: Math.min(extent.y0, y0),
    x1: Math.max(extent.x1, x1), y1: Math.max(extent.y1, y1) };
}

function fit() {
  if (!extent) return;
  const box = $('map').getBoundingClientRect();
  const aspect = box.width > 0 && box.height > 0 ? box.width / box.height : 1.6;
  let w = (extent.x1 - extent.x0) * 1.05 + 1, h = (extent.y1 - extent.y0) * 1.05 + 1;
  if (w / h < aspect) w = h * aspect; else h = w / aspect;
  const cx = (extent.x0 + extent.x1) / 2, cy = -(extent.y0 + extent.y1) / 2;
  view = { x: cx - w / 2, y: cy - h / 2, w, h };
  applyView();
}

function zoom(factor, cx, cy) {
  if (!view) return;
  if (cx === undefined) { cx = view.x + view.w / 2; cy = view.y + view.h / 2; }
  view = { x: cx - (cx - view.x) * factor, y: cy - (cy - view.y) * factor,
    w: view.w * factor, h: view.h * factor };
  applyView();
}

// Client pixel -> SVG units.
function toSvg(clientX, clientY) {
  const p = $('map').createSVGPoint();
  p.x = clientX; p.y = clientY;
  return p.matrixTransform($('map').getScreenCTM().inverse());
}

const pointers = new Map();
let panStart = null, pinchStart = null, dragHandle = null, moved = false;

$('map').addEventListener('pointerdown', (event) => {
  $('map').setPointerCapture(event.pointerId);
  pointers.set(event.pointerId, { x: event.clientX, y: event.clientY });
  moved = false;
  if (event.target.classList.contains('handle')) {
    dragHandle = Number(event.target.dataset.index);
  } else if (pointers.size === 1) {
    panStart = { x: event.clientX, y: event.clientY, view: Object.assign({}, view) };
  } else if (pointers.size === 2) {
    const [a, b] = [...pointers.values()];
    pinchStart = { d: Math.hypot(a.x - b.x, a.y - b.y), view: Object.assign({}, view) };
    panStart = null;
  }
});
$('map').addEventListener('pointermove', (event) => {
  if (!pointers.has(event.pointerId) || !view) return;
  pointers.set(event.pointerId, { x: event.clientX, y: event.clientY });
  if (dragHandle !== null && draft) {
    const p = toSvg(event.clientX, event.clientY);
    draft.points[dragHandle] = [p.x, -p.y];
    drawDraft();
    moved = true;
  } else if (pinchStart && pointers.size === 2) {
    const [a, b] = [...pointers.values()];
    const factor = pinchStart.d / Math.max(1, Math.hypot(a.x - b.x, a.y - b.y));
    view = Object.assign({}, pinchStart.view);
    const c = toSvg((a.x + b.x) / 2, (a.y + b.y) / 2);
    zoom(factor, c.x, c.y);
    moved = true;
  } else if (panStart) {
    const box = $('map').getBoundingClientRect();
    const scale = panStart.view.w / box.width;
    const dx = event.clientX - panStart.x, dy = event.clientY - panStart.y;
    if (Math.hypot(dx, dy) > 4) moved = true;
    view = Object.assign({}, panStart.view, { x: panStart.view.x - dx * scale, y: panStart.view.y - dy * scale });
    applyView();
  }
});
function endPointer(event) {
  const wasTap = !moved && dragHandle === null && pointers.size === 1;
  pointers.delete(event.pointerId);
  if (pointers.size < 2) pinchStart = null;
  if (pointers.size === 0) panStart = null;
  dragHandle = null;
  if (wasTap && draft && event.type === 'pointerup') {
    const p = toSvg(event.clientX, event.clientY);
    draft.points.push([Math.round(p.x * 10) / 10, Math.round(-p.y * 10) / 10]);
    drawDraft();
  }
}
$('map').addEventListener('pointerup', endPointer);
$('map').addEventListener('pointercancel', endPointer);
$('map').addEventListener('wheel', (event) => {
  event.preventDefault();
  const c = toSvg(event.clientX, event.clientY);
  zoom(event.deltaY > 0 ? 1.15 : 1 / 1.15, c.x, c.y);
}, { passive: false });
$('zoom-in').addEventListener('click', () => zoom(1 / 1.4));
$('zoom-out').addEventListener('click', () => zoom(1.4));
$('zoom-fit').addEventListener('click', fit);

// ---------------------------------------------------------------- layers

// Places a north-up image of `meta` (origin = south-west corner, width x height cells).
function placeImage(id, blob, meta) {
  if (objectUrls[id]) URL.revokeObjectURL(objectUrls[id]);
  objectUrls[id] = URL.createObjectURL(blob);
  const image = $(id);
  const w = meta.width * meta.cell_size, h = meta.height * meta.cell_size;
  const x = meta.origin.x, y = meta.origin.y;
  image.setAttribute('href', objectUrls[id]);
  image.setAttribute('x', x);
  image.setAttribute('y', -(y + h));
  image.setAttribute('width', w);
  image.setAttribute('height', h);
  image.dataset.query = meta.query || '';
  grow(x, y, x + w, y + h);
}

function clearImage(id) {
  $(id).removeAttribute('href');
  $(id).dataset.query = '';
}

// What a legend's numbers count: per cell of the site's grid, or per mission.
function unitText(meta) {
  const cell = `${meta.cell_size} m \u00d7 ${meta.cell_size} m cell`;
  switch (meta.layer) {
    case 'presence': return `people per ${cell}, on average over the hour`;
    case 'person_seconds': return `person-seconds per ${cell}`;
    case 'observed_seconds': return `seconds observed per ${cell}`;
    case 'passes': return `people passing per ${cell}`;
    default: return `${meta.unit} (per ${cell})`;
  }
}

function number(v) {
  const x = Number(v);
  return x === 0 ? '0' : Math.abs(x) >= 100 ? x.toFixed(0) : x.toPrecision(2);
}

function setLegend(id, meta) {
  const legend = $(id);
  legend.querySelector('.min').textContent = number(meta.value_min);
  legend.querySelector('.max').textContent = number(meta.value_max);
  legend.querySelector('.unit').textContent = unitText(meta);
  if (meta.colormap_stops) {
    legend.querySelector('.bar').style.background =
      `linear-gradient(90deg, ${meta.colormap_stops.join(', ')})`;
  }
  legend.dataset.colormap = meta.colormap || '';
}

// One heatmap layer into an image; false when the server has nothing for it.
async function loadLayer(imageId, legendId, layer, query) {
  const path = `/sites/${site()}/heatmaps/${layer}`;
  try {
    const meta = await (await call(`${path}.json?${query}`)).json();
    if (meta.known_cells === 0) { clearImage(imageId); return null; }
    const image = await call(`${path}.png?${query}`);
    meta.query = query;
    placeImage(imageId, await image.blob(), meta);
    if (legendId) setLegend(legendId, meta);
    return meta;
  } catch (e) {
    clearImage(imageId);
    if (e.status === 404) return null;  // nothing observed for this selection
    throw e;
  }
}

async function loadStaticMap() {
  try {
    const meta = await (await call(`/sites/${site()}/static-map.json`)).json();
    const image = await call(`/sites/${site()}/static-map.png`);
    meta.origin = { x: meta.origin[0], y: meta.origin[1] };
    placeImage('static-map', await image.blob(), meta);
  } catch (e) {
    clearImage('static-map');
    if (e.status !== 404) throw e;  // a site without a static map shows its layers only
  }
}

async function refreshLayers() {
  $('hour-label').textContent = timeLabel();
  const query = `slot=${slotLabel()}&scale=4` + ($('week-scale').checked ? '&range=week' : '');
  try {
    const people = $('show-people').checked
      ? await loadLayer('people-layer', 'people-legend', 'presence', query) : null;
    if (!$('show-people').checked) clearImage('people-layer');
    $('people-legend').hidden = !people;
    const dirt = $('show-dirt').checked
      ? await loadLayer('dirt-layer', 'dirt-legend', 'dirt', query) : null;
    if (!$('show-dirt').checked) clearImage('dirt-layer');
    $('dirt-legend').hidden = !dirt;
    $('zones-layer').style.display = $('show-zones').checked ? '' : 'none';
    const shown = people || dirt;
    $('map-info').textContent = shown
      ? `${shown.slot}: ${shown.known_cells} cells observed, ${shown.cell_size} m cells`
      : `${slotLabel()}: nothing observed at this hour`;
    if (!view) fit();
    showMessage('');
  } catch (e) {
    showMessage(explain(e));
  }
}

// ---------------------------------------------------------------- zones

function polygonPoints(points) {
  return points.map(([x, y]) => `${x},${-y}`).join(' ');
}

function drawZones() {
  const layer = $('zones-layer');
  layer.replaceChildren();
  for (const zone of zones) {
    const polygon = document.createElementNS(svgNs, 'polygon');
    polygon.setAttribute('points', polygonPoints(zone.polygon));
    polygon.setAttribute('class', 'zone' + (highlighted.has(zone.name) ? ' highlight' : ''));
    polygon.dataset.zone = zone.name;
    layer.append(polygon);
    const cx = zone.polygon.reduce((s, p) => s + p[0], 0) / zone.polygon.length;
    const cy = zone.polygon.reduce((s, p) => s + p[1], 0) / zone.polygon.length;
    const label = document.createElementNS(svgNs, 'text');
    label.setAttribute('x', cx);
    label.setAttribute('y', -cy);
    label.setAttribute('class', 'zone-label');
    label.setAttribute('text-anchor', 'middle');
    label.textContent = zone.name;
    layer.append(label);
    for (const [x, y] of zone.polygon) grow(x, y, x, y);
  }
  $('zone-list').replaceChildren(...zones.map((zone) => {
    const li = document.createElement('li');
    const name = document.createElement('span');
    name.textContent = zone.name;
    const actions = document.createElement('span');
    const edit = document.createElement('button');
    edit.type = 'button'; edit.className = 'link'; edit.textContent = 'edit';
    edit.addEventListener('click', () => startDraft(zone));
    const remove = document.createElement('button');
    remove.type = 'button'; remove.className = 'small'; remove.textContent = 'delete';
    remove.setAttribute('aria-label', 'delete ' + zone.name);
    remove.addEventListener('click', () => deleteZone(zone.name));
    actions.append(edit, ' ', remove);
    li.append(name, actions);
    return li;
  }));
  $('zone').replaceChildren(...zones.map((z) => new Option(z.name, z.name)));
}

async function loadZones() {
  zones = (await (await call(`/sites/${site()}/zones`)).json()).zones;
  drawZones();
}

function drawDraft() {
  const layer = $('draft-layer');
  layer.replaceChildren();
  if (!draft) return;
  const polygon = document.createElementNS(svgNs, 'polygon');
  polygon.setAttribute('points', polygonPoints(draft.points));
  polygon.setAttribute('class', 'draft');
  layer.append(polygon);
  const r = view ? view.w / 120 : 0.3;
  draft.points.forEach(([x, y], index) => {
    const handle = document.createElementNS(svgNs, 'circle');
    handle.setAttribute('cx', x);
    handle.setAttribute('cy', -y);
    handle.setAttribute('r', r);
    handle.setAttribute('class', 'handle');
    handle.dataset.index = index;
    layer.append(handle);
  });
  $('save-zone').disabled = draft.points.length < 3;
}

function startDraft(zone) {
  draft = { points: zone ? zone.polygon.map((p) => [p[0], p[1]]) : [], name: zone ? zone.name : null };
  $('zone-name').value = zone ? zone.name : '';
  $('zone-name').readOnly = Boolean(zone);
  for (const id of ['draw-help', 'zone-name', 'save-zone', 'cancel-zone']) $(id).hidden = false;
  $('draw-zone').hidden = true;
  $('draw-help').textContent = zone ? 'Drag the corners, then save.' : 'Tap the map to add corners.';
  drawDraft();
}

function endDraft() {
  draft = null;
  for (const id of ['draw-help', 'zone-name', 'save-zone', 'cancel-zone']) $(id).hidden = true;
  $('draw-zone').hidden = false;
  drawDraft();
}

async function saveDraft() {
  const name = $('zone-name').value.trim();
  if (!name) { showMessage('Give the zone a name.'); return; }
  try {
    await call(`/sites/${site()}/zones`, {
      method: 'POST',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ name, polygon: draft.points }),
    });
    endDraft();
    await loadZones();
    showMessage('');
  } catch (e) { showMessage(explain(e)); }
}

async function deleteZone(name) {
  if (!confirm(`Delete zone ${name}?`)) return;
  try {
    await call(`/sites/${site()}/zones/${encodeURIComponent(name)}`, { method: 'DELETE' });
    await loadZones();
    showMessage('');
  } catch (e) { showMessage(explain(e)); }
}

$('draw-zone').addEventListener('click', () => startDraft(null));
$('cancel-zone').addEventListener('click', endDraft);
$('save-zone').addEventListener('click', saveDraft);

// ---------------------------------------------------------------- planning

function highlight(names) {
  highlighted = new Set(names);
  drawZones();
}

$('when').addEventListener('submit', async (event) => {
  event.preventDefault();
  try {
    if (!$('zone').value) {
      $('when-answer').replaceChildren(note('This site has no zones yet: an operator draws them on the map.'));
      return;
    }
    const zone = encodeURIComponent($('zone').value);
    // From the next quarter hour, so candidates start at :00, :15, :30 or :45.
    const quarter = 15 * 60e3;
    const from = new Date(Math.ceil(Date.now() / quarter) * quarter);
    const to = new Date(from.getTime() + Number($('window').value) * 3600e3);
    const answer = await (await call(`/sites/${site()}/when-to-clean?zone=${zone}` +
      `&duration=${$('duration').value}&from=${from.toISOString().slice(0, 19)}Z` +
      `&to=${to.toISOString().slice(0, 19)}Z&limit=5`)).json();
    highlight([$('zone').value]);
    if (answer.candidates.length === 0) {
      $('when-answer').replaceChildren(note('No time in this window fits: try a longer window.'));
    } else $('when-answer').replaceChildren(...answer.candidates.map((c) => {
      const li = document.createElement('li');
      const strong = document.createElement('strong');
      strong.textContent = siteTime(c.start);
      const note = document.createElement('span');
      note.className = 'muted';
      note.textContent = c.has_data
        ? `${Math.round(c.confidence * 100)} % confidence (${answer.model || c.model || 'model'})`
        : 'no observations at this time: estimate from other hours';
      li.append(strong, ` \u2013 ${c.expected_people.toFixed(2)} people expected`, document.createElement('br'), note);
      return li;
    }));
    showMessage('');
  } catch (e) { showMessage(explain(e)); }
});

$('where').addEventListener('click', async () => {
  try {
    const answer = await (await call(`/sites/${site()}/where-to-clean`)).json();
    highlight(answer.zones.slice(0, 1).map((z) => z.zone));
    if (answer.zones.length === 0) {
      $('where-answer').replaceChildren(note('This site has no zones yet: an operator draws them on the map.'));
      showMessage('');
      return;
    }
    $('where-answer').replaceChildren(...answer.zones.map((z) => {
      const li = document.createElement('li');
      const strong = document.createElement('strong');
      strong.textContent = `${z.zone} (${z.method} cleaning)`;
      const reason = document.createElement('span');
      reason.className = 'muted';
      reason.textContent = z.reason;
      li.append(strong, document.createElement('br'), reason);
      return li;
    }));
    showMessage('');
  } catch (e) { showMessage(explain(e)); }
});

// ---------------------------------------------------------------- missions

async function showMission(id, layer) {
  try {
    const meta = await loadLayer('mission-layer', 'mission-legend', layer, `mission=${encodeURIComponent(id)}&scale=4`);
    const what = layer === 'dirt' ? 'dirt found' : 'area observed';
    $('map-info').textContent = meta
      ? `mission ${id}: ${what} (${meta.known_cells} cells)`
      : `mission ${id}: nothing to show`;
    $('mission-legend').hidden = !meta;
    if (meta) $('mission-legend').querySelector('.name').textContent = layer === 'dirt' ? 'Mission dirt' : 'Coverage';
    showMessage('');
  } catch (e) { showMessage(explain(e)); }
}

function clearMission() {
  clearImage('mission-layer');
  $('mission-legend').hidden = true;
}
$('clear-mission').addEventListener('click', clearMission);

async function openReport(id) {
  // The report needs the token, so it is fetched here and opened from memory.
  const tab = window.open('', '_blank');
  try {
    const html = await (await call(`/missions/${encodeURIComponent(id)}/report.html`)).blob();
    const url = URL.createObjectURL(html);
    if (tab) tab.location = url; else window.location = url;
  } catch (e) {
    if (tab) tab.close();
    showMessage(explain(e));
  }
}

async function loadMissions() {
  const missions = (await (await call(`/sites/${site()}/missions`)).json()).missions;
  $('mission-list').replaceChildren(...missions.slice(-20).reverse().map((m) => {
    const li = document.createElement('li');
    const name = document.createElement('span');
    name.textContent = `${m.id}` + (m.start ? ` \u00b7 ${siteTime(m.start)}` : '');
    const actions = document.createElement('span');
    for (const [label, f] of [['coverage', () => showMission(m.id, 'observed_seconds')],
      ['dirt', () => showMission(m.id, 'dirt')], ['report', () => openReport(m.id)]]) {
      const b = document.createElement('button');
      b.type = 'button'; b.className = 'link'; b.textContent = label;
      b.dataset.mission = m.id;
      b.addEventListener('click', f);
      actions.append(b, ' ');
    }
    li.append(name, actions);
    return li;
  }));
}

// ---------------------------------------------------------------- sign in, site

let siteSlots = new Map();
let siteZones = new Map();  // site id -> IANA time zone

// An instant as the site's local day and time with its zone: "Tue 8 Dec, 07:15 CET".
function siteTime(iso) {
  return new Date(iso).toLocaleString([], {
    timeZone: siteZones.get($('site').value) || undefined, weekday: 'short', day: 'numeric',
    month: 'short', hour: '2-digit', minute: '2-digit', hourCycle: 'h23', timeZoneName: 'short' });
}

function note(text) {
  const li = document.createElement('li');
  li.className = 'muted empty';
  li.textContent = text;
  return li;
}

async function loadSite() {
  useSlotLength(siteSlots.get($('site').value));
  view = null;
  extent = null;
  highlighted = new Set();
  clearMission();
  // Answers belong to the site they were asked for.
  $('when-answer').replaceChildren();
  $('where-answer').replaceChildren();
  try {
    await loadStaticMap();
    await loadZones();
    await loadMissions();
    await refreshLayers();
  } catch (e) { showMessage(explain(e)); }
}

async function signIn() {
  try {
    const sites = (await (await call('/sites')).json()).sites;
    siteSlots = new Map(sites.map((s) => [s.id, s.slot_minutes]));
    siteZones = new Map(sites.map((s) => [s.id, s.timezone]));
    $('site').replaceChildren(...sites.map((s) => new Option(s.name, s.id)));
    $('app').hidden = false;
    showSignedIn(true);
    showMessage(sites.length ? '' : 'No sites yet.');
    if (sites.length) await loadSite();
  } catch (e) {
    $('app').hidden = true;
    showSignedIn(false);
    showMessage(e.status === 401 || e.status === 403 ? 'Sign-in failed: ' + e.message : e.message);
  }
}

// Signed in, the token field and its help make way for who is signed in and "Sign out".
function showSignedIn(yes) {
  $('signin').hidden = yes;
  $('token-help').hidden = yes;
  $('signed-in').hidden = !yes;
  $('token').value = yes ? '' : $('token').value;
  $('signed-in-as').textContent = yes ? 'signed in' : '';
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
  $('token').value = '';
  showSignedIn(false);
});
$('site').addEventListener('change', loadSite);
for (const id of ['day', 'hour', 'show-people', 'show-dirt', 'show-zones', 'week-scale']) {
  $(id).addEventListener('change', refreshLayers);
}
$('hour').addEventListener('input', () => { $('hour-label').textContent = timeLabel(); });
$('minute').addEventListener('change', refreshLayers);
$('now').addEventListener('click', async () => {
  try {
    const meta = await (await call(`/sites/${site()}/heatmaps/observed_seconds.json?slot=now`)).json();
    const [day, time] = meta.slot.split('-');
    $('day').value = day;
    $('hour').value = Number(time.slice(0, 2));
    $('minute').value = String(Number(time.slice(3, 5) || 0));
    await refreshLayers();
  } catch (e) {
    showMessage(explain(e));
  }
});

window.addEventListener('resize', drawScaleBar);
if (token) signIn();
