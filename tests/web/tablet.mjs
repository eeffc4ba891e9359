// Drives the tablet page in headless Chromium (Debian's, through playwright-core) against the
// server tablet_browser_test.cc started. Every step asserts what an operator would see; any
// failure exits non-zero with the reason. Screenshots go to $SCREENSHOT_DIR.
import { chromium } from 'playwright-core';
import assert from 'node:assert/strict';

const url = process.env.CLEANMAP_URL;
const shots = process.env.SCREENSHOT_DIR || '.';
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu'],
});
const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, hasTouch: true });
const page = await context.newPage();
const errors = [];
page.on('pageerror', (e) => errors.push(e.message));
page.setDefaultTimeout(15000);

async function step(name, f) {
  try {
    await f();
    console.log(`ok: ${name}`);
  } catch (e) {
    await page.screenshot({ path: `${shots}/failed-${name.replace(/\W+/g, '-')}.png` }).catch(() => {});
    console.error(`FAILED: ${name}: ${e.message}`);
    await browser.close();
    process.exit(1);
  }
}

// A hash of an <image>'s pixels as the page holds them, to see a layer change.
const imageDigest = (id) => page.evaluate(async (imageId) => {
  const href = document.getElementById(imageId).getAttribute('href');
  if (!href) return null;
  const bytes = new Uint8Array(await (await fetch(href)).arrayBuffer());
  let h = 2166136261;
  for (const b of bytes) h = Math.imul(h ^ b, 16777619) >>> 0;
  return `${bytes.length}:${h}`;
}, id);

async function signIn(token) {
  if (await page.isVisible('#signout')) await page.click('#signout');
  await page.fill('#token', token);
  await page.click('#signin button[type=submit]');
}

// The load time is printed, not asserted: tests check behaviour, and under the sanitizers (CI)
// the server is several times slower. On the plain build it is 230-440 ms.
await step('page loads', async () => {
  const started = Date.now();
  await page.goto(url, { waitUntil: 'load', timeout: 15000 });
  const ms = Date.now() - started;
  console.log(`page load: ${ms} ms`);
  const icon = await page.evaluate(async () => {
    const href = document.querySelector('link[rel=icon]').href;
    const r = await fetch(href);
    return { status: r.status, type: r.headers.get('content-type') };
  });
  assert.deepEqual(icon, { status: 200, type: 'image/svg+xml' });
});

await step('a newcomer is told where a token comes from', async () => {
  assert.ok(await page.isVisible('#token-help'));
  assert.match(await page.textContent('#token-help'), /cleanmap token create/);
  await page.screenshot({ path: `${shots}/sign-in.png` });
});

await step('a wrong token shows an error', async () => {
  await signIn('not-a-token');
  await page.waitForSelector('#message:not([hidden])');
  assert.match(await page.textContent('#message'), /Sign-in failed/);
  assert.ok(await page.isHidden('#app'));
  await page.screenshot({ path: `${shots}/wrong-token.png` });
});

await step('sign in shows the site with the static map and people', async () => {
  await signIn(process.env.VIEWER_TOKEN);
  await page.waitForSelector('#app:not([hidden])');
  assert.equal(await page.inputValue('#site'), 'shop');
  await page.waitForFunction(() => document.getElementById('static-map').getAttribute('href'));
  assert.equal(await page.evaluate(() => localStorage.getItem('cleanmap.token')), process.env.VIEWER_TOKEN);
  // Signed in: the token field, its button and the help make way for "Sign out".
  assert.ok(await page.isHidden('#token'));
  assert.ok(await page.isHidden('#signin-button'));
  assert.ok(await page.isHidden('#token-help'));
  assert.ok(await page.isVisible('#signout'));
});

await step('a scale bar measures the map and follows the zoom', async () => {
  await page.waitForFunction(() => document.getElementById('scale-bar').dataset.metres);
  const read = () => page.evaluate(() => {
    const bar = document.getElementById('scale-bar');
    const map = document.getElementById('map');
    const box = map.getBoundingClientRect();
    const [, , w, h] = map.getAttribute('viewBox').split(' ').map(Number);
    return { metres: Number(bar.dataset.metres), text: bar.textContent,
      px: bar.querySelector('.ruler').getBoundingClientRect().width,
      metresPerPixel: Math.max(w / box.width, h / box.height) };
  });
  const fitted = await read();
  assert.match(fitted.text, /^\d+ (m|cm)$/);
  // The ruler is as long on screen as its length in metres at the map's scale (2 px borders).
  assert.ok(Math.abs(fitted.px - fitted.metres / fitted.metresPerPixel) <= 5, JSON.stringify(fitted));
  await page.click('#zoom-in');
  await page.click('#zoom-in');
  const zoomed = await read();
  assert.ok(zoomed.metres < fitted.metres, `${zoomed.text} after zooming in, ${fitted.text} before`);
  await page.click('#zoom-fit');
});

await step('the time selector changes the heatmap', async () => {
  await page.selectOption('#day', 'mon');
  await page.fill('#hour', '10');
  await page.dispatchEvent('#hour', 'change');
  await page.waitForFunction(() => document.getElementById('people-layer').dataset.query?.includes('mon-10'));
  const ten = await imageDigest('people-layer');
  assert.ok(ten, 'a heatmap for mon-10');
  assert.match(await page.textContent('#map-info'), /mon-10: \d+ cells observed/);
  assert.ok(await page.isVisible('#people-legend'));
  // The legend says what its numbers count, per what.
  assert.match(await page.textContent('#people-legend .unit'), /people per 0\.2 m × 0\.2 m cell/);
  const tenMax = await page.textContent('#people-legend .max');
  await page.screenshot({ path: `${shots}/people-mon-10.png` });
  await page.fill('#hour', '13');
  await page.dispatchEvent('#hour', 'change');
  await page.waitForFunction(() => document.getElementById('people-layer').dataset.query?.includes('mon-13'));
  const one = await imageDigest('people-layer');
  assert.ok(one && one !== ten, `${await page.textContent('#map-info')} the 13:00 heatmap (${one}) differs from the 10:00 one (${ten})`);
  // One scale for the week: a colour means the same number at 10:00 and at 13:00...
  assert.equal(await page.textContent('#people-legend .max'), tenMax);
  // ...and without it, each hour gets its own scale.
  await page.uncheck('#week-scale');
  await page.waitForFunction(() => !document.getElementById('people-layer').dataset.query?.includes('range=week'));
  const ownOne = await page.textContent('#people-legend .max');
  await page.fill('#hour', '10');
  await page.dispatchEvent('#hour', 'change');
  await page.waitForFunction(() => document.getElementById('people-layer').dataset.query === 'slot=mon-10&scale=4');
  assert.notEqual(await page.textContent('#people-legend .max'), ownOne);
  await page.check('#week-scale');
  await page.waitForFunction(() => document.getElementById('people-layer').dataset.query?.includes('range=week'));
  await page.fill('#hour', '13');
  await page.dispatchEvent('#hour', 'change');
  await page.waitForFunction(() => document.getElementById('people-layer').dataset.query?.includes('mon-13'));
  await page.fill('#hour', '3');
  await page.dispatchEvent('#hour', 'change');
  await page.waitForFunction(() => /nothing observed/.test(document.getElementById('map-info').textContent));
  assert.equal(await imageDigest('people-layer'), null);
  await page.fill('#hour', '10');
  await page.dispatchEvent('#hour', 'change');
  await page.waitForFunction(() => document.getElementById('people-layer').dataset.query?.includes('mon-10'));
});

await step('overlays switch', async () => {
  await page.check('#show-dirt');
  await page.waitForFunction(() => document.getElementById('dirt-layer').getAttribute('href'));
  assert.ok(await page.isVisible('#dirt-legend'));
  assert.match(await page.textContent('#dirt-legend .unit'), /missions/);
  // People and dirt use different colour maps, so both overlays can be told apart.
  assert.equal(await page.getAttribute('#people-legend', 'data-colormap'), 'viridis');
  assert.equal(await page.getAttribute('#dirt-legend', 'data-colormap'), 'ylorbr');
  const gradient = (id) => page.evaluate((i) => document.querySelector(`#${i} .bar`).style.background, id);
  assert.notEqual(await gradient('dirt-legend'), await gradient('people-legend'));
  await page.screenshot({ path: `${shots}/people-and-dirt.png` });
  await page.uncheck('#show-people');
  await page.waitForFunction(() => !document.getElementById('people-layer').getAttribute('href'));
  assert.ok(await page.isHidden('#people-legend'));
  await page.screenshot({ path: `${shots}/dirt-overlay.png` });
  await page.check('#show-people');
  await page.waitForFunction(() => document.getElementById('people-layer').getAttribute('href'));
});

await step('pan and zoom move the view', async () => {
  const before = await page.getAttribute('#map', 'viewBox');
  await page.click('#zoom-in');
  const zoomed = await page.getAttribute('#map', 'viewBox');
  assert.notEqual(zoomed, before);
  const box = await page.locator('#map').boundingBox();
  await page.mouse.move(box.x + 300, box.y + 300);
  await page.mouse.down();
  await page.mouse.move(box.x + 400, box.y + 350, { steps: 5 });
  await page.mouse.up();
  assert.notEqual(await page.getAttribute('#map', 'viewBox'), zoomed);
  await page.click('#zoom-fit');
});

await step('a viewer may not draw zones', async () => {
  await page.click('#draw-zone');
  const box = await page.locator('#map').boundingBox();
  for (const [dx, dy] of [[200, 200], [400, 200], [400, 350]]) await page.mouse.click(box.x + dx, box.y + dy);
  await page.fill('#zone-name', 'not-mine');
  await page.click('#save-zone');
  await page.waitForSelector('#message:not([hidden])');
  assert.match(await page.textContent('#message'), /Not allowed/);
  await page.click('#cancel-zone');
});

await step('an operator draws a zone', async () => {
  await signIn(process.env.OPERATOR_TOKEN);
  await page.waitForFunction(() => document.querySelectorAll('#zone-list li').length === 2);
  await page.click('#draw-zone');
  const box = await page.locator('#map').boundingBox();
  for (const [dx, dy] of [[250, 220], [450, 220], [450, 380], [250, 380]]) {
    await page.mouse.click(box.x + dx, box.y + dy);
  }
  assert.equal(await page.locator('#draft-layer .handle').count(), 4);
  await page.fill('#zone-name', 'aisle-7');
  await page.screenshot({ path: `${shots}/drawing-zone.png` });
  await page.click('#save-zone');
  await page.waitForFunction(() => [...document.querySelectorAll('#zone-list li')].some((li) => li.textContent.includes('aisle-7')));
  const stored = await page.evaluate(async (token) => {
    const r = await fetch('/api/v1/sites/shop/zones', { headers: { Authorization: 'Bearer ' + token } });
    return (await r.json()).zones.find((z) => z.name === 'aisle-7');
  }, process.env.OPERATOR_TOKEN);
  assert.equal(stored.polygon.length, 4);
  // Drawn as a rectangle on screen: two corners share x, two share y (map metres).
  assert.ok(Math.abs(stored.polygon[0][0] - stored.polygon[3][0]) < 0.2);
  assert.ok(Math.abs(stored.polygon[0][1] - stored.polygon[1][1]) < 0.2);
  assert.equal(await page.locator('#zones-layer polygon').count(), 3);
});

await step('when should I clean this zone', async () => {
  await page.selectOption('#zone', 'entrance');
  await page.selectOption('#window', '168');
  await page.click('#when button[type=submit]');
  await page.waitForSelector('#when-answer li');
  assert.ok(await page.locator('#when-answer li').count() >= 1);
  assert.match(await page.textContent('#when-answer li'), /people expected/);
  // Starts on quarter hours, with the day and the site's time zone (Europe/Rome).
  for (const start of await page.locator('#when-answer li strong').allTextContents()) {
    assert.match(start, /\b(Mon|Tue|Wed|Thu|Fri|Sat|Sun)\b.*\b\d{1,2}\b.*\b\d{2}:(00|15|30|45)\b/, start);
    assert.match(start, /CET|CEST|GMT\+1|GMT\+2/, start);
  }
  assert.equal(await page.locator('#zones-layer polygon.highlight').getAttribute('data-zone'), 'entrance');
  await page.screenshot({ path: `${shots}/when-to-clean.png` });
});

await step('what should I clean now', async () => {
  await page.click('#where');
  await page.waitForSelector('#where-answer li');
  assert.ok(await page.locator('#where-answer li').count() >= 3);
  // Each zone's method is the one its reason gives.
  for (const text of await page.locator('#where-answer li').allTextContents()) {
    const method = text.match(/\((wet|dry) cleaning\)/);
    assert.ok(method, text);
    assert.match(text, method[1] === 'wet' ? /wet scrubbing/ : /dry only/, text);
  }
  await page.screenshot({ path: `${shots}/where-to-clean.png` });
});

await step('missions show coverage and open a report', async () => {
  assert.equal(await page.locator('#mission-list li').count(), 3);
  await page.click('#mission-list li:first-child button:has-text("coverage")');
  await page.waitForFunction(() => document.getElementById('mission-layer').getAttribute('href'));
  assert.match(await page.textContent('#map-info'), /mission shop-2: area observed/);
  // The coverage layer has a legend and can be taken off the map.
  assert.ok(await page.isVisible('#mission-legend'));
  assert.match(await page.textContent('#mission-legend .unit'), /seconds observed per/);
  await page.click('#clear-mission');
  assert.equal(await page.getAttribute('#mission-layer', 'href'), null);
  assert.ok(await page.isHidden('#mission-legend'));
  await page.click('#mission-list li:first-child button:has-text("dirt")');
  await page.waitForFunction(() => document.getElementById('mission-layer').dataset.query?.includes('mission=shop-2') &&
    /dirt found/.test(document.getElementById('map-info').textContent));
  await page.screenshot({ path: `${shots}/mission-dirt.png` });
  const [report] = await Promise.all([
    context.waitForEvent('page'),
    page.click('#mission-list li:first-child button:has-text("report")'),
  ]);
  await report.waitForFunction(() => document.body && /shop-2/.test(document.body.innerText));
  const text = await report.innerText('body');
  assert.match(text, /Dirt spots/);
  // Times as the site's clocks showed them (shop-2 started 18:05 in Rome, UTC+1), no UTC.
  assert.match(text, /start\s+2026-12-07 18:05 \+01:00/, text.slice(0, 400));
  assert.match(text, /end\s+2026-12-07 18:25 \+01:00/);
  assert.doesNotMatch(text, /\d\d:\d\d(:\d\d)?Z\b/);
  // An Italian site prints on A4.
  const pageSize = await report.evaluate(() => [...document.styleSheets].flatMap((s) => [...s.cssRules])
    .filter((r) => r instanceof CSSPageRule).map((r) => r.style.getPropertyValue('size')).join());
  assert.equal(pageSize.toLowerCase(), 'a4');
  // The dirt spots' numbers on the map are the table's, each once.
  const tableNumbers = await report.locator('#dirt-spots tr td:first-child').allTextContents();
  const mapNumbers = await report.locator('#coverage svg g.spot text').allTextContents();
  const numeric = (list) => list.filter((n) => /^\d+$/.test(n)).sort((a, b) => a - b);
  assert.ok(numeric(tableNumbers).length > 0, 'the seeded spill left dirt spots');
  assert.deepEqual(numeric(mapNumbers), numeric(tableNumbers));
  assert.equal(new Set(mapNumbers).size, mapNumbers.length);
  // Axes in metres and a scale bar on the map.
  assert.ok(await report.locator('#coverage .tick-x').count() >= 3);
  assert.match(await report.textContent('#coverage .scale-bar'), /^\d+(\.\d+)? m$/);
  assert.equal(await report.textContent('#coverage .title-x'), 'x (m)');
  // The people map's legend gives its ends in numbers, and what they count.
  assert.equal(await report.textContent('#people-legend .min'), '0');
  assert.match(await report.textContent('#people-legend .max'), /^(≥ )?\d+(\.\d+)?$/);
  assert.match(await report.textContent('#people-legend .unit'), /^person-seconds per 0\.20 m × 0\.20 m cell$/);
  // A table with nothing in it says so (the seeded missions met no floor objects).
  assert.equal(await report.textContent('h2:has-text("Floor objects met") + p.none'), 'none');
  await report.screenshot({ path: `${shots}/report.png`, fullPage: true });
  await report.close();
});

await step('the page works on a tablet held upright', async () => {
  await page.setViewportSize({ width: 800, height: 1280 });
  await page.click('#zoom-fit');
  await page.screenshot({ path: `${shots}/tablet-portrait.png`, fullPage: true });
  await page.setViewportSize({ width: 1280, height: 800 });
  await page.click('#zoom-fit');
  await page.screenshot({ path: `${shots}/tablet-landscape.png` });
});

await step('the page works on a phone', async () => {
  await page.setViewportSize({ width: 390, height: 844 });
  await page.click('#zoom-fit');
  const box = await page.locator('#map').boundingBox();
  assert.ok(box.width <= 390 && box.width > 300, `map ${box.width} px wide`);
  await page.screenshot({ path: `${shots}/phone.png`, fullPage: true });
});

await step('a site with half-hour slots gets its own slot labels', async () => {
  assert.ok(await page.locator('#where-answer li').count() > 0);
  await page.selectOption('#site', 'vending');
  await page.waitForSelector('#minute-field:not([hidden])');
  // The previous site's answers are gone, and a site without zones says so.
  assert.equal(await page.locator('#when-answer li').count(), 0);
  assert.equal(await page.locator('#where-answer li').count(), 0);
  await page.click('#where');
  await page.waitForSelector('#where-answer li.empty');
  assert.match(await page.textContent('#where-answer'), /no zones yet/);
  await page.selectOption('#day', 'tue');
  await page.fill('#hour', '9');
  await page.selectOption('#minute', '30');
  await page.waitForFunction(() => document.getElementById('people-layer').dataset.query?.includes('tue-09:30')
    || /tue-09:30/.test(document.getElementById('map-info').textContent));
  assert.ok(await page.isHidden('#message'), await page.textContent('#message'));
  assert.match(await page.textContent('#map-info'), /tue-09:30/);
  await page.selectOption('#site', 'shop');
  await page.waitForSelector('#minute-field', { state: 'hidden' });
});

await step('no script errors', async () => {
  assert.deepEqual(errors, []);
});

await browser.close();
console.log('all checks passed');
