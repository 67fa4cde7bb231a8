#!/usr/bin/env node
// tools/browser/viewer-shot.js: opens tools/viewer in headless chromium on a
// URL that names a .glb (audio optional), seeks to <t> seconds and saves a
// screenshot of the face's canvas (480 x 480) as <out.png>:
//
//   node tools/browser/viewer-shot.js <page-url> <t> <out.png>
//
// Prints "problems N" (console errors, page errors, failed requests), each
// problem and the page's status line; exits 1 when there is a problem or the
// page cannot be driven.
'use strict';
const fs = require('fs');
const { launch, newViewerPage, loadViewer, failed } = require('./browser');

const argv = process.argv.slice(2);
if (argv.length !== 3) {
  console.error('Usage: node viewer-shot.js <page-url> <t> <out.png>\n' +
                'e.g.: node tools/browser/viewer-shot.js "http://127.0.0.1:8000/?glb=u.glb" 0 /tmp/u.png');
  process.exit(2);
}
const [url, ts, outPng] = argv;

(async () => {
  const browser = await launch();
  let rc = 0;
  let problems = [];
  try {
    const opened = await newViewerPage(browser);
    const page = opened.page;
    problems = opened.problems;
    await loadViewer(page, url);
    await page.evaluate((x) => window.lipkitViewer.seek(x), Number(ts));
    fs.writeFileSync(outPng, await page.locator('#face').screenshot());
    console.log('problems ' + problems.length);
    for (const p of problems) console.log('  ' + p);
    console.log('status: ' + (await page.textContent('#status')));
    if (problems.length > 0) rc = 1;
  } catch (e) {
    rc = failed('viewer-shot.js', problems, e);
  } finally {
    await browser.close();
  }
  process.exit(rc);
})();
