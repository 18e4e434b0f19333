// The report viewer in headless Chromium (the system's, driven by playwright-core):
// loads DIR/index.html from file://, waits for the scene, and checks that the canvas is
// not blank, that the walk's animation advances, that a click on a finding flies the
// camera to its pin, that the storey cut-away and the profile switch work, that the
// console shows no error and that no request leaves the folder. Screenshots go to SHOTS.
// Prints one JSON object; exits 1 on any failure.
// Usage: node check.mjs DIR SHOTS [CHROMIUM]
import { chromium } from 'playwright-core';
import { mkdirSync } from 'node:fs';
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const [dirArg, shotsArg, exe = '/usr/bin/chromium'] = process.argv.slice(2);
const dir = resolve(dirArg);
const shots = resolve(shotsArg);
mkdirSync(shots, { recursive: true });
const folder = pathToFileURL(dir).href + '/';
const failures = [];
const checks = {};
const check = (name, ok, detail) => { checks[name] = { ok: !!ok, detail }; if (!ok) failures.push(name); };
const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

const browser = await chromium.launch({
  executablePath: exe,
  headless: true,
  // The flags that keep Chromium off the network (it has none here), and a software
  // WebGL (no GPU on a CI machine).
  args: ['--no-sandbox', '--disable-background-networking', '--disable-component-update',
         '--disable-sync', '--no-first-run', '--disable-quic', '--use-angle=swiftshader',
         '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
});
const page = await browser.newPage({ viewport: { width: 1000, height: 600 } });
const requests = [];
const outside = [];
const consoleErrors = [];
page.on('request', (r) => {
  const u = r.url();
  requests.push(u);
  if (!(u.startsWith(folder) || u.startsWith('data:') || u.startsWith('blob:'))) outside.push(u);
});
page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
page.on('pageerror', (e) => consoleErrors.push(String(e)));
await page.route('**/*', (route) => {
  const u = route.request().url();
  if (u.startsWith(folder) || u.startsWith('data:') || u.startsWith('blob:')) return route.continue();
  outside.push(u);
  return route.abort();
});

try {
  await page.goto(folder + 'index.html');
  await page.waitForFunction(() => window.scanwalkViewer &&
    (window.scanwalkViewer.state.ready || window.scanwalkViewer.state.error), null, { timeout: 90000 });
  const error = await page.evaluate(() => window.scanwalkViewer.state.error);
  check('scene loads', !error, error);
  await page.waitForTimeout(500);
  const painted = await page.evaluate(() => window.scanwalkViewer.paintedFraction());
  check('canvas is not blank', painted > 0.05, { painted });
  await page.screenshot({ path: `${shots}/overview.png` });

  const evaluations = await page.evaluate(() => window.scanwalkViewer.report.evaluations.map((e, i) =>
    ({ i, profile: e.profile, walked: e.walked, reachable: e.reachable, reason: e.reason, findings: e.findings.length })));
  const walker = evaluations.find((e) => e.walked);
  if (walker) {
    await page.selectOption('#profile', String(walker.i));
    const p0 = await page.evaluate(() => window.scanwalkViewer.pelvis());
    await page.click('#play');
    // A software renderer (no GPU here) may draw a frame a second: wait for the clock.
    await page.waitForFunction(() => window.scanwalkViewer.state.time > 0.3, null, { timeout: 30000 })
      .catch(() => {});
    const s = await page.evaluate(() => ({ time: window.scanwalkViewer.state.time, p: window.scanwalkViewer.pelvis(),
      frames: window.scanwalkViewer.state.frames, duration: window.scanwalkViewer.state.duration }));
    check('animation advances', s.time > 0.3 && p0 && s.p && dist(p0, s.p) > 0.05, { p0, ...s });
    await page.click('#play');
    await page.screenshot({ path: `${shots}/walking.png` });
    // The README's picture: the walker a fifth of the way, followed.
    await page.evaluate(() => window.scanwalkViewer.setTime(window.scanwalkViewer.state.duration * 0.2));
    await page.click('#follow');
    await page.waitForFunction(() => !window.scanwalkViewer.inFlight(), null, { timeout: 10000 });
    await page.waitForTimeout(300);
    await page.screenshot({ path: `${shots}/follow.png` });
    await page.click('#follow');
  } else {
    check('animation advances', false, 'no evaluation walked');
  }

  const withFindings = evaluations.find((e) => e.findings > 0 && e.walked) || evaluations.find((e) => e.findings > 0);
  if (withFindings) {
    await page.selectOption('#profile', String(withFindings.i));
    await page.waitForTimeout(200);
    const before = await page.evaluate(() => window.scanwalkViewer.camera());
    const button = page.locator('#findings button').first();
    const j = Number(await button.getAttribute('data-finding'));
    await button.click();
    await page.waitForFunction(() => !window.scanwalkViewer.inFlight(), null, { timeout: 10000 });
    await page.waitForTimeout(100);
    const after = await page.evaluate(() => window.scanwalkViewer.camera());
    const pin = await page.evaluate(([i, j]) => window.scanwalkViewer.markerOf(i, j), [withFindings.i, j]);
    check('a click on a finding flies the camera to its pin',
      pin && dist(after.target, pin) < 0.05 && dist(before.position, after.position) > 0.1,
      { before, after, pin });
    await page.screenshot({ path: `${shots}/finding.png` });
  } else {
    check('a click on a finding flies the camera to its pin', false, 'no findings');
  }

  await page.selectOption('#storey', '0');
  await page.waitForTimeout(200);
  const cut = await page.evaluate(() => window.scanwalkViewer.paintedFraction());
  check('storey cut-away leaves a picture', cut > 0.01, { painted: cut });
  await page.screenshot({ path: `${shots}/storey0.png` });
  await page.selectOption('#storey', 'all');

  for (const e of evaluations) {
    await page.selectOption('#profile', String(e.i));
    const status = await page.textContent('#status');
    const ok = status.includes(e.profile) && (e.reachable || (e.reason && status.includes(e.reason)));
    check(`status of ${e.profile}`, ok, status);
  }
  await page.keyboard.press('f');
  await page.waitForTimeout(900);
  await page.screenshot({ path: `${shots}/keyboard-fit.png` });
} catch (err) {
  check('no exception in the test', false, String(err && err.stack || err));
}
check('console shows no error', consoleErrors.length === 0, consoleErrors);
check('no request outside the folder', outside.length === 0, outside);
check('the page requested its own files', requests.some((u) => u.endsWith('/scene.js')), requests.slice(0, 12));
await browser.close();
console.log(JSON.stringify({ folder, shots, failures, checks }, null, 1));
process.exit(failures.length ? 1 : 0);
