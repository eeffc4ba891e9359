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
  await page.screenshot({ path: `${shots}/people-mon-10.png` });
  await page.fill('#hour', '13');
  await page.dispatchEvent('#hour', 'change');
  await page.waitForFunction(() => document.getElementById('people-layer').dataset.query?.includes('mon-13'));
  const one = await imageDigest('people-layer');
  assert.ok(one && one !== ten, `${await page.textContent('#map-info')} the 13:00 heatmap (${one}) differs from the 10:00 one (${ten})`);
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
  assert.equal(await page.locator('#zones-layer polygon.highlight').getAttribute('data-zone'), 'entrance');
  await page.screenshot({ path: `${shots}/when-to-clean.png` });
});

await step('what should I clean now', async () => {
  await page.click('#where');
  await page.waitForSelector('#where-answer li');
  assert.ok(await page.locator('#where-answer li').count() >= 3);
  assert.match(await page.textContent('#where-answer li'), /\((wet|dry)\)/);
});

await step('missions show coverage and open a report', async () => {
  assert.equal(await page.locator('#mission-list li').count(), 3);
  await page.click('#mission-list li:first-child button:has-text("coverage")');
  await page.waitForFunction(() => document.getElementById('mission-layer').getAttribute('href'));
  assert.match(await page.textContent('#map-info'), /mission shop-2: area observed/);
  await page.click('#mission-list li:first-child button:has-text("dirt")');
  await page.waitForFunction(() => document.getElementById('mission-layer').dataset.query?.includes('mission=shop-2') &&
    /dirt found/.test(document.getElementById('map-info').textContent));
  await page.screenshot({ path: `${shots}/mission-dirt.png` });
  const [report] = await Promise.all([
    context.waitForEvent('page'),
    page.click('#mission-list li:first-child button:has-text("report")'),
  ]);
  await report.waitForFunction(() => document.body && /shop-2/.test(document.body.innerText));
  assert.match(await report.innerText('body'), /Dirt spots|dirt/i);
  await report.screenshot({ path: `${shots}/report.png`, fullPage: true });
  await report.close();
});

await step('the page works on a phone', async () => {
  await page.setViewportSize({ width: 390, height: 844 });
  await page.click('#zoom-fit');
  const box = await page.locator('#map').boundingBox();
  assert.ok(box.width <= 390 && box.width > 300, `map ${box.width} px wide`);
  await page.screenshot({ path: `${shots}/phone.png`, fullPage: true });
});

await step('a site with half-hour slots gets its own slot labels', async () => {
  await page.selectOption('#site', 'vending');
  await page.waitForSelector('#minute-field:not([hidden])');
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
