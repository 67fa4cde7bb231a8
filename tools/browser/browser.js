// tools/browser/browser.js: starts Debian's chromium headless through
// playwright-core (pinned in package-lock.json; `npm ci` here, which
// `make deps` does).  playwright-core brings no browser of its own: the one
// used is /usr/bin/chromium (Debian package chromium), or $LIPKIT_CHROMIUM.
'use strict';
const fs = require('fs');

let playwright;
try {
  playwright = require('playwright-core');
} catch (e) {
  console.error('browser.js: the npm package playwright-core is not installed; ' +
                'run `npm ci` in ' + __dirname + ' (or `make deps`)');
  process.exit(1);
}

const executablePath = process.env.LIPKIT_CHROMIUM || '/usr/bin/chromium';

async function launch() {
  if (!fs.existsSync(executablePath)) {
    throw new Error('browser.js: ' + executablePath + ' not found (Debian package chromium)');
  }
  const args = [
    // WebGL on the CPU (SwiftShader through ANGLE): the same pictures on
    // machines with and without a GPU, and no GPU process to fail.
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    // GL in the browser process and a software compositor: no separate GPU
    // process to start, which halved the time of a test on a busy 2-core
    // machine (4 s against 8 s for a page with one WebGL canvas).
    '--in-process-gpu', '--disable-gpu-compositing',
    // Audio may start without a click (the tests press no Play button).
    '--autoplay-policy=no-user-gesture-required',
    '--mute-audio',
  ];
  // Chromium's sandbox refuses to run as root (containers, CI).
  if (process.getuid && process.getuid() === 0) args.push('--no-sandbox');
  return playwright.chromium.launch({ executablePath, headless: true, args });
}

// Collects what a page reports as wrong: console errors, uncaught
// exceptions, failed requests and HTTP errors.
function watchPage(page) {
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push('console error: ' + m.text()); });
  page.on('pageerror', (e) => problems.push('page error: ' + e.message));
  page.on('requestfailed', (r) => problems.push('request failed: ' + r.url() + ' ' + (r.failure() || {}).errorText));
  page.on('response', (r) => { if (r.status() >= 400) problems.push('HTTP ' + r.status() + ': ' + r.url()); });
  return problems;
}

// A new 800x900 page of browser, watched from the start (watchPage), so
// that a failure while loading is in problems too: { page, problems }.
async function newViewerPage(browser) {
  const page = await browser.newPage({ viewport: { width: 800, height: 900 } });
  return { page, problems: watchPage(page) };
}

// Opens the viewer at url in page and waits until it is ready.
async function loadViewer(page, url) {
  await page.goto(url);
  await page.waitForFunction(() => window.lipkitViewer !== undefined, null, { timeout: 10000 });
  await page.evaluate(() => window.lipkitViewer.ready);
}

// The end of a check that threw: the problems seen so far, then the error,
// both printed; returns the exit status (1).
function failed(name, problems, e) {
  console.log('problems ' + problems.length);
  for (const p of problems) console.log('  ' + p);
  console.error(name + ': ' + (e && e.message ? e.message : e));
  return 1;
}

module.exports = { launch, watchPage, newViewerPage, loadViewer, executablePath, failed };
