// tools/abtest/abtest.js: the A/B test page (see index.html).  Reads
// pairs.tsv (pair-id, left video, right video), shows the pairs in that
// order, and at the end offers answers-<rater>.tsv as a download:
//   # lipkit A/B test answers, rater <rater>
//   <pair-id> TAB left|right|same
// window.abtest exposes the state for tests (pairs, answers, current pair,
// and the answers' text).
'use strict';
(function () {
  const $ = (id) => document.getElementById(id);
  const params = new URLSearchParams(window.location.search);
  const state = { pairs: [], answers: [], index: -1, rater: '', loaded: false, objectUrls: [] };
  const raterInput = $('rater');
  const beginButton = $('begin');
  const choiceButtons = Array.from(document.querySelectorAll('#choices button'));
  const validRater = (s) => /^[A-Za-z0-9_-]+$/.test(s);

  function fail(message) {
    const p = $('start-status');
    p.textContent = message;
    p.className = 'error';
    console.error('abtest: ' + message);
  }

  function answersText() {
    const lines = ['# lipkit A/B test answers, rater ' + state.rater];
    for (const a of state.answers) lines.push(a.pair + '\t' + a.answer);
    return lines.join('\n') + '\n';
  }

  function fileName() { return 'answers-' + state.rater + '.tsv'; }

  function download() {
    const blob = new Blob([answersText()], { type: 'text/tab-separated-values' });
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = fileName();
    document.body.appendChild(a);
    a.click();
    a.remove();
  }

  // python3 -m http.server answers no Range requests, without which a
  // browser cannot seek (or always replay) a video: each video is fetched
  // whole and played from a blob: URL.
  async function loadVideo(el, url) {
    const r = await fetch(url);
    if (!r.ok) throw new Error('cannot load ' + url + ': HTTP ' + r.status);
    const src = URL.createObjectURL(await r.blob());
    state.objectUrls.push(src);
    await new Promise((resolve, reject) => {
      el.onloadeddata = () => resolve();
      el.onerror = () => reject(new Error('cannot play ' + url));
      el.src = src;
      el.load();
    });
  }

  async function showPair(i) {
    state.index = i;
    for (const b of choiceButtons) b.disabled = true;
    for (const u of state.objectUrls) URL.revokeObjectURL(u);
    state.objectUrls = [];
    const p = state.pairs[i];
    $('trial').dataset.pair = p.id;
    $('trial').dataset.ready = 'false';
    $('progress').textContent = 'Pair ' + (i + 1) + ' of ' + state.pairs.length;
    try {
      await Promise.all([loadVideo($('left'), p.left), loadVideo($('right'), p.right)]);
    } catch (e) {
      console.error('abtest: pair ' + p.id + ': ' + e.message);
      $('progress').textContent += ' (' + e.message + ')';
    }
    for (const b of choiceButtons) b.disabled = false;
    $('trial').dataset.ready = 'true';
  }

  function finish() {
    $('trial').hidden = true;
    for (const id of ['left', 'right']) { $(id).pause(); $(id).removeAttribute('src'); }
    $('done').hidden = false;
    $('file-name').textContent = fileName();
    $('answers-text').value = answersText();
    state.finished = true;
    download();
  }

  function answer(choice) {
    if (state.index < 0 || state.index >= state.pairs.length) return;
    for (const id of ['left', 'right']) $(id).pause();
    state.answers.push({ pair: state.pairs[state.index].id, answer: choice });
    if (state.index + 1 < state.pairs.length) showPair(state.index + 1);
    else finish();
  }

  for (const b of choiceButtons) b.addEventListener('click', () => answer(b.dataset.answer));
  $('save').addEventListener('click', download);
  const updateBegin = () => { beginButton.disabled = !(state.loaded && validRater(raterInput.value)); };
  raterInput.addEventListener('input', updateBegin);
  beginButton.addEventListener('click', () => {
    state.rater = raterInput.value;
    $('start').hidden = true;
    $('trial').hidden = false;
    showPair(0);
  });
  if (params.has('rater')) raterInput.value = params.get('rater');

  fetch('pairs.tsv').then((r) => {
    if (!r.ok) throw new Error('pairs.tsv: HTTP ' + r.status);
    return r.text();
  }).then((text) => {
    for (const line of text.split('\n')) {
      if (line.trim() === '' || line.startsWith('#')) continue;
      const f = line.split('\t');
      if (f.length !== 3) throw new Error('pairs.tsv: bad line "' + line + '"');
      state.pairs.push({ id: f[0], left: f[1], right: f[2] });
    }
    if (state.pairs.length === 0) throw new Error('pairs.tsv has no pairs');
    $('num-pairs').textContent = String(state.pairs.length);
    state.loaded = true;
    updateBegin();
  }).catch((e) => fail('cannot start the test: ' + e.message));

  window.abtest = { state, answersText, fileName };
})();
