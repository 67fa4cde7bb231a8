#!/usr/bin/env node
// tools/browser/abtest-rater.js: a scripted rater for the A/B test page
// (tools/abtest, built by egs/synth/s5/local/make_ab_test.sh).  Opens the
// page in headless chromium, types the rater's name, and for each pair the
// page shows waits for both videos to load and clicks the answer that
// <choices-file> gives for that pair (lines "<pair-id> left|right|same").
// The page's download (answers-<rater>.tsv) is saved into <download-dir>.
//
//   node tools/browser/abtest-rater.js <page-url> <rater> <choices-file> <download-dir>
//
// Prints problems N (console errors, page errors, failed requests) and each
// problem, the pairs shown with their videos' sizes and durations, and the
// saved file; exits 1 on a problem, a pair without a choice or no download.
'use strict';
const fs = require('fs');
const path = require('path');
const { launch, watchPage } = require('./browser');

if (process.argv.length !== 6) {
  console.error('Usage: node abtest-rater.js <page-url> <rater> <choices-file> <download-dir>\n' +
                'e.g.: node tools/browser/abtest-rater.js http://127.0.0.1:8000/ r1 choices.txt /tmp/dl');
  process.exit(2);
}
const [url, rater, choicesFile, downloadDir] = process.argv.slice(2);
const choices = {};
for (const line of fs.readFileSync(choicesFile, 'utf8').split('\n')) {
  const f = line.trim().split(/\s+/);
  if (f.length === 2) choices[f[0]] = f[1];
}

(async () => {
  fs.mkdirSync(downloadDir, { recursive: true });
  const browser = await launch();
  let rc = 0;
  try {
    const context = await browser.newContext({ acceptDownloads: true, viewport: { width: 900, height: 700 } });
    const page = await context.newPage();
    const problems = watchPage(page);
    await page.goto(url);
    await page.fill('#rater', rater);
    await page.click('#begin');
    const n = await page.evaluate(() => window.abtest.state.pairs.length);
    const lines = [];
    let download = null;
    for (let i = 0; i < n; i++) {
      await page.waitForFunction((k) => window.abtest.state.index === k &&
        document.getElementById('trial').dataset.ready === 'true', i, { timeout: 10000 });
      const info = await page.evaluate(() => {
        const v = (id) => { const e = document.getElementById(id); return e.videoWidth + 'x' + e.videoHeight + ' ' + e.duration.toFixed(2) + ' s'; };
        return { pair: document.getElementById('trial').dataset.pair,
                 progress: document.getElementById('progress').textContent,
                 left: v('left'), right: v('right') };
      });
      if (i === 0) await page.screenshot({ path: path.join(downloadDir, 'pair1.png') });
      const choice = choices[info.pair];
      if (!choice) throw new Error('no choice for pair ' + info.pair + ' in ' + choicesFile);
      lines.push(info.progress + ': ' + info.pair + ', left ' + info.left + ', right ' + info.right + ': ' + choice);
      if (i === n - 1) {
        // The last answer triggers the download.
        [download] = await Promise.all([
          page.waitForEvent('download', { timeout: 10000 }),
          page.click('#choices button[data-answer="' + choice + '"]'),
        ]);
      } else {
        await page.click('#choices button[data-answer="' + choice + '"]');
      }
    }
    const name = download.suggestedFilename();
    const saved = path.join(downloadDir, name);
    await download.saveAs(saved);
    const shown = await page.evaluate(() => document.getElementById('answers-text').value);
    await page.screenshot({ path: path.join(downloadDir, 'done.png') });
    console.log('problems ' + problems.length);
    for (const p of problems) console.log('  ' + p);
    for (const l of lines) console.log(l);
    console.log('saved ' + name + (fs.readFileSync(saved, 'utf8') === shown ? ', the same as the page shows' : ', NOT the text the page shows'));
    if (problems.length > 0) rc = 1;
  } catch (e) {
    console.error('abtest-rater.js: ' + (e && e.stack ? e.stack : e));
    rc = 1;
  } finally {
    await browser.close();
  }
  process.exit(rc);
})();
