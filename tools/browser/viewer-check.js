#!/usr/bin/env node
// tools/browser/viewer-check.js: opens tools/viewer in headless chromium on
// a URL that names a .glb and its audio, seeks to two times, takes a
// screenshot of the face's canvas at each (t1.png, t2.png, and t1 again as
// t1-again.png) and prints what it found:
//
//   node tools/browser/viewer-check.js [--inputs=<file.glb>,<file.wav>] <page-url> <t1> <t2> <out-dir>
//
// With --inputs the files are chosen in the page's two file inputs (as a
// user does) instead of being named in the URL.
//
// Lines: problems N (console errors, page errors, failed requests), each
// problem, the page's status line, output colour space, clip and audio
// durations, the audio time after each seek (t2 by the scrub bar) and the
// morph weight of jawOpen there, the share of the canvas's pixels that
// differ between t1 and t2 and between t1 and t1 again, and whether 0.5 s of
// playing (the Play button, pressed twice) advances the audio clock and the
// mixer with it.
// Exits 1 when the page reports a problem or cannot be driven.
'use strict';
const fs = require('fs');
const path = require('path');
const { launch, newViewerPage, loadViewer, failed } = require('./browser');

const argv = process.argv.slice(2);
let inputs = null;
if (argv.length > 0 && argv[0].startsWith('--inputs=')) inputs = argv.shift().slice(9).split(',');
if (argv.length !== 4 || (inputs && inputs.length !== 2)) {
  console.error('Usage: node viewer-check.js [--inputs=<file.glb>,<file.wav>] <page-url> <t1> <t2> <out-dir>\n' +
                'e.g.: node tools/browser/viewer-check.js "http://127.0.0.1:8000/?glb=u.glb&audio=u.wav" 0.5 1.2 /tmp/shots');
  process.exit(2);
}
const [url, t1s, t2s, outDir] = argv;
const t1 = Number(t1s), t2 = Number(t2s);

// Share of pixels (0..1) whose RGB differ by more than 8 in any channel,
// decoded by the browser itself (no PNG library needed).
async function pixelDiff(page, a, b) {
  return page.evaluate(async ([a64, b64]) => {
    const load = (s) => new Promise((res, rej) => {
      const im = new Image(); im.onload = () => res(im); im.onerror = rej;
      im.src = 'data:image/png;base64,' + s;
    });
    const [ia, ib] = await Promise.all([load(a64), load(b64)]);
    const px = (im) => {
      const c = document.createElement('canvas'); c.width = im.width; c.height = im.height;
      const g = c.getContext('2d'); g.drawImage(im, 0, 0);
      return g.getImageData(0, 0, im.width, im.height).data;
    };
    const pa = px(ia), pb = px(ib);
    if (pa.length !== pb.length) return 1;
    let n = 0;
    for (let i = 0; i < pa.length; i += 4) {
      if (Math.abs(pa[i] - pb[i]) > 8 || Math.abs(pa[i + 1] - pb[i + 1]) > 8 ||
          Math.abs(pa[i + 2] - pb[i + 2]) > 8) n++;
    }
    return n / (pa.length / 4);
  }, [a.toString('base64'), b.toString('base64')]);
}

(async () => {
  fs.mkdirSync(outDir, { recursive: true });
  const browser = await launch();
  let rc = 0;
  let problems = [];
  try {
    const opened = await newViewerPage(browser);
    const page = opened.page;
    problems = opened.problems;
    await loadViewer(page, url);
    if (inputs) {
      await page.setInputFiles('#glb-file', inputs[0]);
      await page.waitForFunction(() => window.lipkitViewer.state.clip !== null, null, { timeout: 10000 });
      await page.setInputFiles('#audio-file', inputs[1]);
      await page.waitForFunction(() => window.lipkitViewer.state.audioReady, null, { timeout: 10000 });
    }
    const info = { duration: await page.evaluate(() => window.lipkitViewer.state.duration) };
    const face = page.locator('#face');
    // t1 through the page's seek(), t2 by moving the scrub bar as a user does.
    const shot = async (t, name, scrub) => {
      let got;
      if (scrub) {
        await page.fill('#scrub', String(t));
        got = await page.evaluate(async (x) => {
          const v = window.lipkitViewer;
          const t0 = performance.now();
          while ((v.audio.seeking || Math.abs(v.audio.currentTime - x) > 1e-3) && performance.now() - t0 < 5000) {
            await new Promise((r) => setTimeout(r, 10));
          }
          await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
          return v.audio.currentTime;
        }, t);
      } else {
        got = await page.evaluate((x) => window.lipkitViewer.seek(x), t);
      }
      const jaw = await page.evaluate(() => {
        const v = window.lipkitViewer.state;
        return v.mesh.morphTargetInfluences[v.mesh.morphTargetDictionary.jawOpen];
      });
      const png = await face.screenshot();
      fs.writeFileSync(path.join(outDir, name), png);
      return { got, jaw, png };
    };
    const a = await shot(t1, 't1.png');
    const b = await shot(t2, 't2.png', true);
    const a2 = await shot(t1, 't1-again.png');
    await page.screenshot({ path: path.join(outDir, 'page.png') });
    const cs = await page.evaluate(() => window.lipkitViewer.renderer.outputColorSpace);
    const clipDur = await page.evaluate(() => window.lipkitViewer.state.clip.duration);
    // Play from t1 for 0.5 s of wall time: the audio clock moves and the
    // mixer's time is the audio's;
    // with the Play button (pressed again to pause).
    await page.evaluate((x) => window.lipkitViewer.seek(x), t1);
    await page.click('#play');
    await page.waitForFunction(() => window.lipkitViewer.state.playing, null, { timeout: 5000 });
    await page.waitForTimeout(500);
    await page.click('#play');
    const played = await page.evaluate(async (start) => {
      const v = window.lipkitViewer;
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
      return { audio: v.audio.currentTime, mixer: v.state.mixer.time, start, playing: v.state.playing,
               scrub: Number(document.getElementById('scrub').value) };
    }, t1);
    const dAB = await pixelDiff(page, a.png, b.png);
    const dAA = await pixelDiff(page, a.png, a2.png);
    console.log('problems ' + problems.length);
    for (const p of problems) console.log('  ' + p);
    console.log('status: ' + (await page.textContent('#status')));
    console.log('output colour space ' + cs);
    console.log('clip duration ' + clipDur.toFixed(3) + ' s, page duration ' + info.duration.toFixed(3) + ' s');
    console.log('seek ' + t1 + ' -> audio at ' + a.got.toFixed(3) + ', jawOpen ' + a.jaw.toFixed(4));
    console.log('scrub bar to ' + t2 + ' -> audio at ' + b.got.toFixed(3) + ', jawOpen ' + b.jaw.toFixed(4));
    console.log('seek ' + t1 + ' again -> audio at ' + a2.got.toFixed(3) + ', jawOpen ' + a2.jaw.toFixed(4));
    console.log('pixels differing t1 vs t2 ' + dAB.toFixed(4));
    console.log('pixels differing t1 vs t1 again ' + dAA.toFixed(4));
    const advanced = played.audio - played.start;
    if (played.playing) console.log('still playing after the second click on Play');
    console.log('playing 0.5 s advanced the audio by ' + (advanced > 0.1 ? 'more than 0.1 s' : advanced.toFixed(3) + ' s') +
      ', mixer - audio ' + (Math.abs(played.mixer - Math.min(played.audio, clipDur)) < 1e-3 ? '< 1 ms' : (played.mixer - played.audio).toFixed(3)) +
      ', scrub bar - audio ' + (Math.abs(played.scrub - played.audio) < 1e-3 ? '< 1 ms' : (played.scrub - played.audio).toFixed(3)));
    if (problems.length > 0) rc = 1;
  } catch (e) {
    rc = failed('viewer-check.js', problems, e);
  } finally {
    await browser.close();
  }
  process.exit(rc);
})();
